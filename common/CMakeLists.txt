# The shared ray tracer: library `mc`. One concept per header in mc/.
file(GLOB MC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mc/*.cpp)
add_library(mc STATIC ${MC_SOURCES})
target_include_directories(mc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# stb's headers, vendored (#include <stb/stb_image_write.h>); SYSTEM: their warnings are not ours.
target_include_directories(mc SYSTEM PUBLIC ${PROJECT_SOURCE_DIR}/third_party)
# Value-initialise GLM vectors so an uninitialised Vec3 is 0, never garbage.
target_compile_definitions(mc PUBLIC GLM_FORCE_CTOR_INIT GLM_FORCE_XYZW_ONLY)
target_link_libraries(mc PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE mclab_warnings)
