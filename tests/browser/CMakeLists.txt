# The demo page and the lecture in headless Chromium (check_demo_page.sh): the pages a quick demo
# run writes must show every image and log no error, every slide must work by its keys (a
# screenshot of each is kept in slides/), and the checkers must catch a broken page. Both are
# SKIPPED (exit 77) where no Chromium is installed.
if(TARGET mclab-demo)
  # The lab sections come from the reference solutions' drivers (a student's skeleton driver
  # stops at the first function not written yet).
  set(demo_drivers)
  file(GLOB lab_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/labs/[0-9][0-9]_*)
  foreach(dir ${lab_dirs})
    get_filename_component(lab ${dir} NAME)
    if(TARGET lab${lab}_solution)
      list(APPEND demo_drivers --driver ${lab}=$<TARGET_FILE:lab${lab}_solution>)
    endif()
  endforeach()
  # The time-against-error sections come from the benchmarks, as ./mclab demo runs them.
  mclab_demo_benchmarks(benchmarks)
  foreach(benchmark ${benchmarks})
    list(APPEND demo_drivers --driver ${benchmark})
  endforeach()
  set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_demo_page.sh --demo $<TARGET_FILE:mclab-demo>
            ${demo_drivers})
  add_test(NAME browser/demo_page
           COMMAND sh ${check} --work ${CMAKE_CURRENT_BINARY_DIR}/demo_page
                   --screenshot ${CMAKE_CURRENT_BINARY_DIR}/demo-screenshot.png
                   --screenshot ${PROJECT_SOURCE_DIR}/out/demo-screenshot.png
                   --lecture --slides ${CMAKE_CURRENT_BINARY_DIR}/slides)
  add_test(NAME browser/broken_page_fails
           COMMAND sh ${check} --work ${CMAKE_CURRENT_BINARY_DIR}/broken_page --self-test --lecture)
  set_tests_properties(browser/demo_page browser/broken_page_fails PROPERTIES
                       SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)
endif()
