# The autograder's statistics: hypothesis tests with Boost.Math p-values (header-only).
find_package(Boost 1.74 REQUIRED)

add_library(mcgrade_stats STATIC stats.cpp)
target_include_directories(mcgrade_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcgrade_stats PUBLIC Boost::headers PRIVATE mclab_warnings)

if(MCLAB_BUILD_TESTS)
  add_executable(mcgrade_stats_tests test_stats.cpp)
  target_link_libraries(mcgrade_stats_tests PRIVATE mcgrade_stats mc mclab_catch2 mclab_warnings)
  include(Catch)
  catch_discover_tests(mcgrade_stats_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS unit)
endif()
