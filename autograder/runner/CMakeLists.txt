# The autograder's sandbox runner: runs untrusted probe programs in a child process (parent side,
# child_process.h) and carries their results back over a data channel (channel.h).
add_library(mcgrade_runner STATIC channel.cpp child_process.cpp sandbox.cpp)
# Both "channel.h" and "runner/channel.h" work for users.
target_include_directories(mcgrade_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mcgrade_runner PUBLIC mc PRIVATE mclab_warnings)

if(MCLAB_BUILD_TESTS)
  # Misbehaving programs standing in for student code, one per way of failing: child_<name>.
  file(GLOB RUNNER_TEST_CHILDREN CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_children/*.cpp)
  set(RUNNER_TEST_CHILD_TARGETS)
  foreach(source ${RUNNER_TEST_CHILDREN})
    get_filename_component(name ${source} NAME_WE)
    add_executable(child_${name} ${source})
    target_link_libraries(child_${name} PRIVATE mcgrade_runner mclab_warnings)
    set_target_properties(child_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                   ${CMAKE_CURRENT_BINARY_DIR}/test_children)
    list(APPEND RUNNER_TEST_CHILD_TARGETS child_${name})
  endforeach()

  add_executable(mcgrade_runner_tests test_runner.cpp test_channel.cpp
                                    test_sandbox.cpp)
  target_link_libraries(mcgrade_runner_tests PRIVATE mcgrade_runner mclab_catch2 mclab_warnings
                                                     Threads::Threads)
  target_compile_definitions(mcgrade_runner_tests
                             PRIVATE MCGRADE_TEST_CHILDREN_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_children")
  add_dependencies(mcgrade_runner_tests ${RUNNER_TEST_CHILD_TARGETS})
  include(Catch)
  catch_discover_tests(mcgrade_runner_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS unit)
endif()
