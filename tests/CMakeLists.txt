# One Catch2 executable; every tests/test_*.cpp is part of it, one file per concept of `mc`.
file(GLOB MC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(mc_tests ${MC_TEST_SOURCES})
target_link_libraries(mc_tests PRIVATE mc mclab_catch2 mclab_warnings)
target_compile_definitions(mc_tests PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(Catch)
catch_discover_tests(mc_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS unit)
add_subdirectory(browser)
add_subdirectory(render_cache)
add_subdirectory(release)
add_subdirectory(gradescope)
add_subdirectory(watch)
# Labs and the autograder include the BVH's API alone, never its internals.
add_test(NAME mc/bvh_detail_includes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bvh_detail_includes.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/bvh_detail_includes)
set_tests_properties(mc/bvh_detail_includes PROPERTIES LABELS unit)
