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

# The benchmarks of labs 1-4 run the reference solutions (mclab_lab_sources, from each lab's
# manifest), so a student release (no solutions/) does not build them.
mclab_lab_sources(integrateSources integrateIncludes 01_integrate SOLUTION)
mclab_lab_sources(stratifySources stratifyIncludes 02_stratify SOLUTION)
if(integrateSources AND stratifySources)
  add_executable(mclab-bench-integrate bench_integrate.cpp ${integrateSources} ${stratifySources})
  target_include_directories(mclab-bench-integrate PRIVATE ${integrateIncludes} ${stratifyIncludes})
  target_link_libraries(mclab-bench-integrate PRIVATE mc mclab_warnings)
endif()

# mclab-bench-disc: lab 3's disc samplers, independent and stratified.
mclab_lab_sources(samplingSources samplingIncludes 03_sampling SOLUTION)
if(samplingSources)
  add_executable(mclab-bench-disc bench_disc.cpp ${samplingSources})
  target_include_directories(mclab-bench-disc PRIVATE ${samplingIncludes})
  target_link_libraries(mclab-bench-disc PRIVATE mc mclab_warnings)
endif()

# mclab-bench-area-light: lab 4's strategies.
mclab_lab_sources(areaLightSources areaLightIncludes 04_area_light SOLUTION)
if(areaLightSources)
  add_executable(mclab-bench-area-light bench_area_light.cpp ${areaLightSources})
  target_include_directories(mclab-bench-area-light PRIVATE ${areaLightIncludes})
  target_compile_definitions(mclab-bench-area-light PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(mclab-bench-area-light PRIVATE mc mclab_warnings)
endif()


# mclab-bench-path: lab 7's path tracers, and Shirley's Cornell box at the book's size.
mclab_lab_sources(pathSources pathIncludes 07_path_tracing SOLUTION)
if(pathSources)
  add_executable(mclab-bench-path bench_path.cpp ${pathSources})
  target_include_directories(mclab-bench-path PRIVATE ${pathIncludes})
  target_compile_definitions(mclab-bench-path PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(mclab-bench-path PRIVATE lab_driver mc mclab_warnings)
endif()
