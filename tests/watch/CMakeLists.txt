# ./mclab watch: grades, grades again after a save, and not before one. Sources ./mclab for its
# watch_loop and runs it on this build's grader, so the test builds nothing itself.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/solutions OR NOT TARGET mclab-grade)
  return()
endif()
add_test(NAME mclab/watch_grades_again_after_a_save
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/watch_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:mclab-grade> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(mclab/watch_grades_again_after_a_save PROPERTIES TIMEOUT 300 LABELS slow)
