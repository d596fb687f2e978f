# The Gradescope autograder (tools/make-gradescope.sh): build the zip, unpack it into a simulated
# /autograder in a temporary folder and run its run_autograder there on a few submissions, with
# this build's grader (setup.sh's build step is the same CMake build). Needs no root; as root it
# also checks that student code cannot read the solutions or the hidden tests.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/solutions OR NOT TARGET mclab-grade
   OR NOT TARGET mclab-gradescope-results OR NOT TARGET mclab-strip-hidden)
  return()
endif()
add_test(NAME gradescope/run_autograder
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gradescope_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(gradescope/run_autograder PROPERTIES LABELS slow TIMEOUT 600)
