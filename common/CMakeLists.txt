# The shared ray tracer: library `mc`. One concept per header in mc/.
file(GLOB MC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mc/*.cpp)
# Each concept's tests sit beside it as mc/test_<concept>.cpp, in one Catch2 program.
set(MC_TEST_SOURCES ${MC_SOURCES})
list(FILTER MC_SOURCES EXCLUDE REGEX "/test_[^/]*\\.cpp$")
list(FILTER MC_TEST_SOURCES INCLUDE REGEX "/test_[^/]*\\.cpp$")
add_library(mc STATIC ${MC_SOURCES})
target_include_directories(mc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# stb's headers, vendored (#include <stb/stb_image_write.h>); SYSTEM: their warnings are not ours.
target_include_directories(mc SYSTEM PUBLIC ${PROJECT_SOURCE_DIR}/third_party)
# Value-initialise GLM vectors so an uninitialised Vec3 is 0, never garbage.
target_compile_definitions(mc PUBLIC GLM_FORCE_CTOR_INIT GLM_FORCE_XYZW_ONLY)
target_link_libraries(mc PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE mclab_warnings)

if(MCLAB_BUILD_TESTS)
  add_executable(mc_tests ${MC_TEST_SOURCES})
  target_link_libraries(mc_tests PRIVATE mc mclab_catch2 mclab_warnings)
  target_compile_definitions(mc_tests PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  include(Catch)
  catch_discover_tests(mc_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS unit)
endif()
