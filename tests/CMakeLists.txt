# One Catch2 executable; every tests/test_*.cpp is part of it, one file per concept of `mc`.
file(GLOB MC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(mc_tests main.cpp ${MC_TEST_SOURCES})
target_link_libraries(mc_tests PRIVATE mc Catch2::Catch2 mclab_warnings)
target_compile_definitions(mc_tests PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(Catch)
catch_discover_tests(mc_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_subdirectory(browser)
