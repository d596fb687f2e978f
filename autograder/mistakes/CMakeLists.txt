# The catalogue of common mistakes, correct alternatives and hostile submissions: one CTest test
# per folder <lab>/<id>/ holding expect.json (a patch of a base file, or why the folder holds a
# whole file), checked by check_submission against what mclab-grade reports.
add_library(catalogue_patch STATIC patched_submission.cpp)
target_include_directories(catalogue_patch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(catalogue_patch PUBLIC nlohmann_json::nlohmann_json PRIVATE mclab_warnings)
add_executable(check_submission check_submission.cpp)
target_link_libraries(check_submission PRIVATE catalogue_patch nlohmann_json::nlohmann_json
                      mclab_warnings)

# A patch that does not apply fails naming the entry, the pair and the fix.
add_executable(catalogue_patch_tests test_patched_submission.cpp)
target_link_libraries(catalogue_patch_tests PRIVATE catalogue_patch mclab_catch2 mclab_warnings)
target_compile_definitions(catalogue_patch_tests PRIVATE
                           CHECK_SUBMISSION="$<TARGET_FILE:check_submission>")
add_dependencies(catalogue_patch_tests check_submission)
catch_discover_tests(catalogue_patch_tests TEST_PREFIX "catalogue_patch/" PROPERTIES LABELS unit)

if(TARGET mclab-grade)
  file(GLOB catalogue_expectations CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*/expect.json)
  foreach(expectation ${catalogue_expectations})
    get_filename_component(case_dir ${expectation} DIRECTORY)
    file(RELATIVE_PATH case_name ${CMAKE_CURRENT_SOURCE_DIR} ${case_dir})
    add_test(NAME catalogue/${case_name}
             COMMAND check_submission --grader $<TARGET_FILE:mclab-grade> --root ${PROJECT_SOURCE_DIR}
                     --case ${case_dir} --seed 1)
    # The grader must finish: a hung grader fails the test instead of stalling the suite (the
    # whole-run entries grade all six labs, which takes a minute or two on a loaded machine).
    set_tests_properties(catalogue/${case_name} PROPERTIES TIMEOUT 300 LABELS catalogue
                                                           SKIP_RETURN_CODE 77)
  endforeach()
endif()
