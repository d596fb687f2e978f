# With a seed the course has no reference for, lab 6's program says it fell back to its own
# render. (Included by labs/CMakeLists.txt with that folder current.)
if(TARGET lab06_glossy_solution)
  add_test(NAME lab06_glossy/course_reference_fallback_says_so
           COMMAND sh -c "rm -rf out_06_fallback && $<TARGET_FILE:lab06_glossy_solution> --quick --seed 7 --out out_06_fallback | grep -F 'reference: your own high-sample render (no course reference for this scene)'"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
