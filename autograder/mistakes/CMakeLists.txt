# The catalogue of common mistakes, correct alternatives and hostile submissions: one CTest test
# per folder <lab>/<id>/ holding a student file and expect.json, checked by check_submission
# against what mclab-grade reports.
add_executable(check_submission check_submission.cpp)
target_link_libraries(check_submission PRIVATE nlohmann_json::nlohmann_json mclab_warnings)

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
