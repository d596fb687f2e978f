# The student release (tools/make-release.sh): cut it into a temporary folder, check what it
# leaves out, then build it from scratch there, grade its skeleton and write its demo page.
# Slow (a whole build of the release tree). Only in a tree with something to leave out: a
# release's own tests/ skips it.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/solutions OR NOT TARGET mclab-strip-hidden
   OR NOT TARGET mclab-gradescope-results)
  return()
endif()
add_test(NAME release/student_release
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/release_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work $<TARGET_FILE:mclab-strip-hidden>
                 $<TARGET_FILE:mclab-gradescope-results> ${CMAKE_CXX_COMPILER})
set_tests_properties(release/student_release PROPERTIES LABELS slow TIMEOUT 900)
