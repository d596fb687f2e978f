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
  mclab_demo_benchmarks(benchmarks)
  list(APPEND programs ${benchmarks})
  add_test(NAME render_cache/demo_reuses_everything
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/demo_reuses_everything_test.sh
                   ${CMAKE_CURRENT_BINARY_DIR}/demo_twice $<TARGET_FILE:mclab-demo> ${programs})
  set_tests_properties(render_cache/demo_reuses_everything PROPERTIES LABELS program TIMEOUT 600)
endif()
