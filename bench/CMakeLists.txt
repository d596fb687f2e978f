# Benchmarks: print figures, assert nothing. See docs/performance.md.
add_executable(mclab-bench-rays bench_rays.cpp)
target_link_libraries(mclab-bench-rays PRIVATE mc mclab_warnings)

# Embree 3 is optional: with it, the benchmark traces the same rays through Embree side by side.
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_link_libraries(mclab-bench-rays PRIVATE embree)
  target_compile_definitions(mclab-bench-rays PRIVATE MCLAB_HAVE_EMBREE=1)
  message(STATUS "mclab-bench-rays: comparing with Embree ${embree_VERSION}")
else()
  message(STATUS "mclab-bench-rays: Embree 3 not found, the Embree comparison is skipped")
endif()
