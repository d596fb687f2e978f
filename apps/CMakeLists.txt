# Programs built on `mc`.

# The lecture demo: renders the scenes in scenes/ and writes an HTML page showing them.
add_executable(mclab-demo demo_main.cpp html_page.cpp preview_shading.cpp)
target_link_libraries(mclab-demo PRIVATE mc mclab_warnings)
target_compile_definitions(mclab-demo PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
