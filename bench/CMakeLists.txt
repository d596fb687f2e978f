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

# mclab-bench-integrate compares estimators for labs 1-2 built on the reference solutions, so a
# student release (no solutions/) does not build it.
set(MCLAB_INTEGRATE_SOLUTION ${PROJECT_SOURCE_DIR}/solutions/01_integrate/integrate.cpp)
set(MCLAB_STRATIFY_SOLUTION ${PROJECT_SOURCE_DIR}/solutions/02_stratify/stratify.cpp)
if(EXISTS ${MCLAB_INTEGRATE_SOLUTION} AND EXISTS ${MCLAB_STRATIFY_SOLUTION})
  add_executable(mclab-bench-integrate bench_integrate.cpp ${MCLAB_INTEGRATE_SOLUTION}
                                       ${MCLAB_STRATIFY_SOLUTION})
  target_include_directories(mclab-bench-integrate PRIVATE ${PROJECT_SOURCE_DIR}/labs/01_integrate
                                                           ${PROJECT_SOURCE_DIR}/labs/02_stratify)
  target_link_libraries(mclab-bench-integrate PRIVATE mc mclab_warnings)
endif()

# mclab-bench-disc: lab 3's disc samplers, independent and stratified, on the reference solution.
set(MCLAB_SAMPLING_SOLUTION ${PROJECT_SOURCE_DIR}/solutions/03_sampling/sampling.cpp)
if(EXISTS ${MCLAB_SAMPLING_SOLUTION})
  add_executable(mclab-bench-disc bench_disc.cpp ${MCLAB_SAMPLING_SOLUTION})
  target_include_directories(mclab-bench-disc PRIVATE ${PROJECT_SOURCE_DIR}/labs/03_sampling)
  target_link_libraries(mclab-bench-disc PRIVATE mc mclab_warnings)
endif()

# mclab-bench-area-light: lab 4's strategies on the reference solutions of labs 2-4.
set(MCLAB_AREA_LIGHT_SOLUTION ${PROJECT_SOURCE_DIR}/solutions/04_area_light/area_light.cpp)
if(EXISTS ${MCLAB_AREA_LIGHT_SOLUTION} AND EXISTS ${MCLAB_SAMPLING_SOLUTION})
  add_executable(mclab-bench-area-light bench_area_light.cpp ${MCLAB_AREA_LIGHT_SOLUTION}
                 ${MCLAB_SAMPLING_SOLUTION} ${MCLAB_STRATIFY_SOLUTION}
                 ${PROJECT_SOURCE_DIR}/labs/04_area_light/integrators.cpp)
  target_include_directories(mclab-bench-area-light PRIVATE
                             ${PROJECT_SOURCE_DIR}/labs/02_stratify ${PROJECT_SOURCE_DIR}/labs/03_sampling
                             ${PROJECT_SOURCE_DIR}/labs/04_area_light)
  target_compile_definitions(mclab-bench-area-light PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(mclab-bench-area-light PRIVATE mc mclab_warnings)
endif()
