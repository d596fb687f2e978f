# Programs built on `mc`.

# The lecture demo: renders the scenes in scenes/ and writes an HTML page showing them.
add_executable(mclab-demo demo_main.cpp html_page.cpp lecture_page.cpp preview_shading.cpp
                          scene_preview.cpp)
target_link_libraries(mclab-demo PRIVATE mc nlohmann_json::nlohmann_json mclab_warnings)
target_compile_definitions(mclab-demo PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The demo page lists every lab: run lab 1's and lab 6's programs (lab 6 stops at lab 4's function
# on the skeleton), leave the others without a section, and check the page's headings.
if(MCLAB_BUILD_TESTS)
  add_test(NAME demo/lists_every_lab
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/demo_lists_every_lab.sh $<TARGET_FILE:mclab-demo>
                   ${CMAKE_CURRENT_BINARY_DIR}/demo_lists_every_lab ${PROJECT_SOURCE_DIR}/labs
                   $<TARGET_FILE:lab01_integrate> $<TARGET_FILE:lab06_glossy>)
  set_tests_properties(demo/lists_every_lab PROPERTIES LABELS program)
endif()
