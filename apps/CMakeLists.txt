# Programs built on `mc`.
add_executable(mclab-render render_main.cpp)
target_link_libraries(mclab-render PRIVATE mc mclab_warnings)
