# Image tests: comparing a rendered image with a stored reference, the reference store, the
# judge helper labs 4-6 call, and the mclab-references command that regenerates the references.
add_library(mcgrade_image STATIC image_compare.cpp image_figures.cpp reference_store.cpp
                                 image_test.cpp reference_generation.cpp)
# Headers include "core/...", "stats/...", "runner/..." and "image/..." from the autograder folder.
target_include_directories(mcgrade_image PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mcgrade_image PUBLIC mcgrade_core mcgrade_stats mcgrade_runner mc
                      nlohmann_json::nlohmann_json PRIVATE mclab_warnings)

add_executable(mclab-references references_main.cpp)
target_link_libraries(mclab-references PRIVATE mcgrade_image mclab_warnings)

if(MCLAB_BUILD_TESTS)
  # A stand-in lab probe rendering an analytic image (tests/test_probe.cpp).
  add_executable(test_image_probe tests/test_probe.cpp)
  target_link_libraries(test_image_probe PRIVATE mcgrade_runner mc mclab_warnings)
  target_include_directories(test_image_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

  add_executable(mcgrade_image_tests tests/test_image_compare.cpp
                                     tests/test_reference_store.cpp tests/test_image_test.cpp)
  target_link_libraries(mcgrade_image_tests PRIVATE mcgrade_image mclab_catch2 mclab_warnings)
  target_compile_definitions(mcgrade_image_tests PRIVATE
    MCGRADE_TEST_IMAGE_PROBE="$<TARGET_FILE:test_image_probe>"
    MCGRADE_TEST_IMAGE_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/tests/root"
    MCGRADE_REFERENCES_COMMAND="$<TARGET_FILE:mclab-references>")
  add_dependencies(mcgrade_image_tests test_image_probe mclab-references)
  include(Catch)
  catch_discover_tests(mcgrade_image_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS unit)
endif()
