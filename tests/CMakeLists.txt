# The end-to-end tests: the handouts against the manifests, the demo page in a browser, the render
# cache, a student release, Gradescope, watch. Unit tests sit beside the code they test.
add_executable(mclab_handout_tests test_handouts.cpp)
target_link_libraries(mclab_handout_tests PRIVATE nlohmann_json::nlohmann_json mclab_catch2
                                                  mclab_warnings)
target_compile_definitions(mclab_handout_tests PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(Catch)
catch_discover_tests(mclab_handout_tests PROPERTIES LABELS unit)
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
