# A demo run twice (demo_reuses_everything_test.sh): the lab programs, the solutions' when
# solutions/ is there, and the benchmarks the demo runs, then mclab-demo, as ./mclab demo does.
if(TARGET mclab-demo)
  set(programs)
  file(GLOB lab_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/labs/[0-9][0-9]_*)
  foreach(dir ${lab_dirs})
    get_filename_component(lab ${dir} NAME)
    if(TARGET lab${lab}_solution)
      list(APPEND programs ${lab}=$<TARGET_FILE:lab${lab}_solution>)
    endif()
  endforeach()
  foreach(pair "02_time_against_error=mclab-bench-integrate" "03_time_against_error=mclab-bench-disc"
               "04_time_against_error=mclab-bench-area-light" "07_time_against_error=mclab-bench-path")
    string(REPLACE "=" ";" parts ${pair})
    list(GET parts 0 section)
    list(GET parts 1 bench)
    if(TARGET ${bench})
      list(APPEND programs ${section}=$<TARGET_FILE:${bench}>)
    endif()
  endforeach()
  add_test(NAME render_cache/demo_reuses_everything
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/demo_reuses_everything_test.sh
                   ${CMAKE_CURRENT_BINARY_DIR}/demo_twice $<TARGET_FILE:mclab-demo> ${programs})
  set_tests_properties(render_cache/demo_reuses_everything PROPERTIES LABELS program TIMEOUT 600)
endif()
