# The autograder: statistics, the sandbox runner, reports, each lab's tests, and mclab-grade.
add_subdirectory(stats)
add_subdirectory(runner)
# Image tests and mclab-references (links mcgrade_core, defined below).
add_subdirectory(image)

# How mclab-grade compiles a submission's probe: the same compiler, flags, definitions and
# libraries as the suite itself (one program: every inline function has one definition).
set(PROBE_COMPILER "${CMAKE_CXX_COMPILER}")
string(TOUPPER "${CMAKE_BUILD_TYPE}" _probe_config)
set(PROBE_COMPILE_FLAGS "${CMAKE_CXX${CMAKE_CXX_STANDARD}_STANDARD_COMPILE_OPTION} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_probe_config}}")
set(PROBE_LINK_FLAGS "")
if(MCLAB_SANITIZE)
  string(APPEND PROBE_COMPILE_FLAGS " -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
  string(APPEND PROBE_LINK_FLAGS " -fsanitize=address,undefined")
endif()
# The link is a tenth of a probe build with gold, a third with GNU ld; the linker changes no code.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=gold" MCLAB_LINKER_GOLD)
if(MCLAB_LINKER_GOLD AND NOT APPLE)
  string(APPEND PROBE_LINK_FLAGS " -fuse-ld=gold")
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(PROBE_PRECOMPILED_HEADERS true)
else()
  set(PROBE_PRECOMPILED_HEADERS false)
endif()
separate_arguments(PROBE_COMPILE_FLAGS UNIX_COMMAND "${PROBE_COMPILE_FLAGS}")
separate_arguments(PROBE_LINK_FLAGS UNIX_COMMAND "${PROBE_LINK_FLAGS}")
set(PROBE_SOURCE_DIR "${PROJECT_SOURCE_DIR}")
set(PROBE_DEFINITIONS "GLM_FORCE_CTOR_INIT;GLM_FORCE_XYZW_ONLY")
set(PROBE_INCLUDE_DIRS "$<TARGET_PROPERTY:glm::glm,INTERFACE_INCLUDE_DIRECTORIES>;$<TARGET_PROPERTY:nlohmann_json::nlohmann_json,INTERFACE_INCLUDE_DIRECTORIES>;${STB_INCLUDE_DIR}")
set(PROBE_IMPLICIT_INCLUDE_DIRS "${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES}")
set(PROBE_LIBRARIES "$<TARGET_FILE:mcgrade_runner>;$<TARGET_FILE:mc>")
set(PROBE_CACHE_DIR "${CMAKE_CURRENT_BINARY_DIR}/probe-cache")
configure_file(core/probe_toolchain.h.in ${CMAKE_CURRENT_BINARY_DIR}/probe_toolchain.h.in @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/probe_toolchain.h
     INPUT ${CMAKE_CURRENT_BINARY_DIR}/probe_toolchain.h.in)

add_library(mcgrade_core STATIC
  core/result.cpp core/lab_spec.cpp core/lab_test.cpp core/job_runner.cpp core/object_cache.cpp
  core/probe_build.cpp
  core/quadrature.cpp
  core/estimator_checks.cpp core/heatmap_svg.cpp core/registry.cpp core/grading.cpp
  core/diagnosis_rule.cpp)
target_include_directories(mcgrade_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(mcgrade_core PUBLIC mcgrade_stats mcgrade_runner mc nlohmann_json::nlohmann_json
                      PRIVATE mclab_warnings)

# Each lab's judge, from its manifest's "judge" (sources in autograder/labs/<lab>/) and the
# judges' own tests from "judge_tests". An OBJECT library: every judge's MCLAB_REGISTER_LAB is
# linked into whatever grades (core/lab_registry.h).
set(judgeSources "")
set(judgeTestSources "")
foreach(manifest ${MCLAB_LAB_MANIFESTS})
  get_filename_component(judgeDir ${manifest} DIRECTORY)
  mclab_manifest_list(sources ${manifest} judge)
  mclab_manifest_list(tests ${manifest} judge_tests)
  list(TRANSFORM sources PREPEND ${judgeDir}/)
  list(TRANSFORM tests PREPEND ${judgeDir}/)
  list(APPEND judgeSources ${sources})
  list(APPEND judgeTestSources ${tests})
endforeach()
add_library(mcgrade_judges OBJECT ${judgeSources})
target_link_libraries(mcgrade_judges PUBLIC mcgrade_core mcgrade_image PRIVATE mclab_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/test_report.cpp)
  add_subdirectory(report)
  # --batch: many submissions, each graded by mclab-grade in a child process.
  add_library(mcgrade_batch STATIC batch/batch.cpp)
  target_include_directories(mcgrade_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(mcgrade_batch PUBLIC mcgrade_core mcgrade_report mcgrade_runner
                        PRIVATE mclab_warnings Threads::Threads)
  add_executable(mclab-grade grade_main.cpp)
  target_link_libraries(mclab-grade PRIVATE mcgrade_judges mcgrade_core mcgrade_report mcgrade_batch
                                            mclab_warnings)
endif()

if(MCLAB_BUILD_TESTS)
  # The judges' own exact answers, checked against independent computations.
  add_executable(mcgrade_judge_tests core/test_lab_registry.cpp ${judgeTestSources})
  target_link_libraries(mcgrade_judge_tests PRIVATE mcgrade_judges mclab_catch2 mclab_warnings)
  target_compile_definitions(mcgrade_judge_tests PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(mcgrade_judge_tests PROPERTIES LABELS unit)
  # The numbers of a check line: digits that show the distance to the bound, NaN and p < α never
  # on an ok line.
  add_executable(mcgrade_check_line_tests core/test_check_lines.cpp)
  target_link_libraries(mcgrade_check_line_tests PRIVATE mcgrade_core mclab_catch2 mclab_warnings)
  catch_discover_tests(mcgrade_check_line_tests TEST_PREFIX "check_lines/" PROPERTIES LABELS unit)
  add_executable(mcgrade_core_tests core/test_object_cache.cpp
                 core/test_job_runner.cpp core/test_probe_flags.cpp core/test_diagnosis_rule.cpp)
  target_link_libraries(mcgrade_core_tests PRIVATE mcgrade_core mclab_catch2 mclab_warnings)
  target_include_directories(mcgrade_core_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_compile_definitions(mcgrade_core_tests PRIVATE MCLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(mcgrade_core_tests PROPERTIES LABELS unit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mistakes/CMakeLists.txt) # not in a student release
    add_subdirectory(mistakes)
  endif()
  # The reference solutions get full marks with two random seeds (each run fails a correct
  # solution with probability at most 1e-4; a failure prints its seed to reproduce it).
  if(EXISTS ${PROJECT_SOURCE_DIR}/solutions AND TARGET mclab-grade)
    add_test(NAME grade/solutions_full_marks
             COMMAND mclab-grade --submission ${PROJECT_SOURCE_DIR}/solutions --repeat 2 --strict
                     --trust-submission)
    set_tests_properties(grade/solutions_full_marks PROPERTIES LABELS slow)
    # Batch grading: a temporary folder holding the solutions, the skeleton, a compile error, an
    # empty folder and a stray file.
    add_executable(mcgrade_batch_tests batch/test_batch.cpp)
    target_link_libraries(mcgrade_batch_tests PRIVATE mcgrade_batch catalogue_patch mclab_catch2
                                                      mclab_warnings)
    target_compile_definitions(mcgrade_batch_tests PRIVATE
                               MCLAB_GRADER="$<TARGET_FILE:mclab-grade>"
                               MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(mcgrade_batch_tests mclab-grade)
    include(Catch)
    catch_discover_tests(mcgrade_batch_tests TEST_PREFIX "batch/" PROPERTIES TIMEOUT 600 LABELS batch)
  endif()
endif()
