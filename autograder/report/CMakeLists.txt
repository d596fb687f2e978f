# The autograder's report writers: terminal, Gradescope results.json, JUnit XML, HTML.
add_library(mcgrade_report STATIC terminal_report.cpp gradescope_json.cpp junit_xml.cpp
                                  html_report.cpp report_text.cpp)
# Headers include "core/result.h" and "report/xxx.h"-style paths from the autograder folder.
target_include_directories(mcgrade_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/..)
# mcgrade_core holds core/result.cpp (statusName, visibilityName).
target_link_libraries(mcgrade_report PUBLIC mcgrade_core mc nlohmann_json::nlohmann_json
                      PRIVATE mclab_warnings)

if(MCLAB_BUILD_TESTS)
  add_executable(mcgrade_report_tests test_report.cpp)
  target_link_libraries(mcgrade_report_tests PRIVATE mcgrade_report mclab_catch2 mclab_warnings)
  include(Catch)
  catch_discover_tests(mcgrade_report_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS unit)
endif()
