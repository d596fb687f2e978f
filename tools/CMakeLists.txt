# Packaging tools: the student release (make-release.sh) and the Gradescope autograder
# (make-gradescope.sh, autograder/gradescope/). Small C++ programs, because the machines they run
# on have no python or jq.

# The student's copy of a lab.json: only the visible tests (also lists their reference images).
add_executable(mclab-strip-hidden strip_hidden.cpp)
target_link_libraries(mclab-strip-hidden PRIVATE nlohmann_json::nlohmann_json mclab_warnings)

# Completes and checks Gradescope results.json files (uses the batch grader's completion).
if(TARGET mcgrade_batch)
  add_executable(mclab-gradescope-results gradescope_results.cpp)
  target_link_libraries(mclab-gradescope-results PRIVATE mcgrade_batch mcgrade_core mclab_warnings)
endif()
