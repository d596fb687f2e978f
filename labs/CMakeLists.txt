# The lab programs. Each lab is built twice when solutions/ is present: `labNN_name` from the
# student's file in labs/, and `labNN_name_solution` from solutions/ (what the demo shows).
add_library(lab_driver STATIC common/driver.cpp common/slide_render.cpp common/timed_render.cpp)
target_link_libraries(lab_driver PUBLIC mc PRIVATE mclab_warnings)

function(mclab_lab number name studentFile)
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${number}_${name})
  set(target lab${number}_${name})
  add_executable(${target} ${dir}/main.cpp ${dir}/${studentFile})
  target_include_directories(${target} PRIVATE ${dir})
  target_link_libraries(${target} PRIVATE lab_driver mclab_warnings)
  set(solution ${PROJECT_SOURCE_DIR}/solutions/${number}_${name}/${studentFile})
  if(EXISTS ${solution})
    add_executable(${target}_solution ${dir}/main.cpp ${solution})
    target_include_directories(${target}_solution PRIVATE ${dir})
    target_link_libraries(${target}_solution PRIVATE lab_driver mclab_warnings)
  endif()
endfunction()

# The student's own program (built from labs/): it either runs to the end and writes its demo
# section (the lab is done), or stops with the message naming the function still to write (the
# skeleton). A crash, or a failure with any other message, fails. So the test passes on the
# skeleton as handed out and on a finished lab alike.
function(mclab_student_program_test lab)
  if(NOT MCLAB_BUILD_TESTS)
    return()
  endif()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/student_${lab})
  add_test(NAME lab${lab}/student_program_runs
           COMMAND sh -c "rm -rf '${out}'; log=$($<TARGET_FILE:lab${lab}> --quick --out '${out}' 2>&1); rc=$?; printf '%s\\n' \"$log\"; if [ $rc -eq 0 ]; then test -s '${out}/section.json'; else printf '%s' \"$log\" | grep -q 'is not implemented yet'; fi")
endfunction()


mclab_lab(01 integrate integrate.cpp)
mclab_lab(02 stratify stratify.cpp)
mclab_lab(03 sampling sampling.cpp)

# Smoke tests: the solution's driver writes its table, plot and demo section; the untouched
# skeleton's driver stops with a message naming the function to write, not a crash.
if(MCLAB_BUILD_TESTS)
  foreach(lab 01_integrate 02_stratify)
    if(TARGET lab${lab}_solution)
      add_test(NAME lab${lab}/driver_writes_outputs
               COMMAND ${CMAKE_COMMAND} -E env
                       sh -c "rm -rf out_${lab} && $<TARGET_FILE:lab${lab}_solution> --quick --out out_${lab} && test -s out_${lab}/table.txt && test -s out_${lab}/convergence.svg && test -s out_${lab}/section.json"
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    endif()
    mclab_student_program_test(${lab})
  endforeach()
endif()

# Lab 3 writes pictures and a table of moments, not a convergence plot.
if(MCLAB_BUILD_TESTS)
  if(TARGET lab03_sampling_solution)
    set(lab3Outputs table.txt section.json disc_rejection.png disc_polar.png disc_concentric.png
                    disc_wrong_right.png grid_polar_concentric.png triangle.png triangle_3d.png)
    list(TRANSFORM lab3Outputs PREPEND " && test -s out_03_sampling/")
    string(JOIN "" lab3Checks ${lab3Outputs})
    add_test(NAME lab03_sampling/driver_writes_outputs
             COMMAND sh -c "rm -rf out_03_sampling && $<TARGET_FILE:lab03_sampling_solution> --quick --out out_03_sampling${lab3Checks}"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    # The solution's rejection sampler draws from its generator: its draws must be countable.
    set_tests_properties(lab03_sampling/driver_writes_outputs PROPERTIES
                         FAIL_REGULAR_EXPRESSION "could not count")
  endif()
  mclab_student_program_test(03_sampling)
endif()

# A lab that builds on earlier labs' functions. USES lists those labs' files (NN_name/file.cpp):
# `labNN_name` links the student's copies from labs/, `labNN_name_solution` the solutions'
# copies from solutions/ (their headers stay in labs/). GIVEN lists the lab's own given sources
# beside main.cpp. MCLAB_SOURCE_DIR lets the driver find scenes/.
function(mclab_lab_using number name studentFile)
  cmake_parse_arguments(ARG "" "" "GIVEN;USES" ${ARGN})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${number}_${name})
  set(target lab${number}_${name})
  set(given "")
  foreach(file ${ARG_GIVEN})
    list(APPEND given ${dir}/${file})
  endforeach()
  set(includes ${dir})
  set(studentUses "")
  set(solutionUses "")
  set(haveSolutions TRUE)
  foreach(file ${ARG_USES})
    list(APPEND studentUses ${CMAKE_CURRENT_SOURCE_DIR}/${file})
    list(APPEND solutionUses ${PROJECT_SOURCE_DIR}/solutions/${file})
    get_filename_component(usedDir ${CMAKE_CURRENT_SOURCE_DIR}/${file} DIRECTORY)
    list(APPEND includes ${usedDir})
    if(NOT EXISTS ${PROJECT_SOURCE_DIR}/solutions/${file})
      set(haveSolutions FALSE)
    endif()
  endforeach()
  add_executable(${target} ${dir}/main.cpp ${given} ${dir}/${studentFile} ${studentUses})
  set(targets ${target})
  set(solution ${PROJECT_SOURCE_DIR}/solutions/${number}_${name}/${studentFile})
  if(EXISTS ${solution} AND haveSolutions)
    add_executable(${target}_solution ${dir}/main.cpp ${given} ${solution} ${solutionUses})
    list(APPEND targets ${target}_solution)
    # Only the solution's program writes and checks the course's reference images (labs 4-6).
    target_compile_definitions(${target}_solution PRIVATE MCLAB_COURSE_REFERENCE_COMMANDS)
  endif()
  foreach(t ${targets})
    target_include_directories(${t} PRIVATE ${includes})
    target_link_libraries(${t} PRIVATE lab_driver mclab_warnings)
    target_compile_definitions(${t} PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()

mclab_lab_using(04 area_light area_light.cpp GIVEN integrators.cpp
                USES 02_stratify/stratify.cpp 03_sampling/sampling.cpp)

if(MCLAB_BUILD_TESTS)
  if(TARGET lab04_area_light_solution)
    add_test(NAME lab04_area_light/driver_writes_outputs
             COMMAND ${CMAKE_COMMAND} -E env
                     sh -c "rm -rf out_04_area_light && $<TARGET_FILE:lab04_area_light_solution> --quick --out out_04_area_light && test -s out_04_area_light/table.txt && test -s out_04_area_light/section.json && test -s out_04_area_light/lab4_quad_light_n0016.png && test -s out_04_area_light/lab4_quad_light_n0016.pfm"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(lab04_area_light/driver_writes_outputs PROPERTIES
                         FAIL_REGULAR_EXPRESSION "NaN/Inf")
  endif()
  mclab_student_program_test(04_area_light)
endif()

mclab_lab_using(05 sphere_light sphere_light.cpp GIVEN integrators.cpp)

if(MCLAB_BUILD_TESTS)
  if(TARGET lab05_sphere_light_solution)
    add_test(NAME lab05_sphere_light/driver_writes_outputs
             COMMAND sh -c "rm -rf out_05_sphere_light && $<TARGET_FILE:lab05_sphere_light_solution> --quick --out out_05_sphere_light && test -s out_05_sphere_light/table.txt && test -s out_05_sphere_light/section.json && test -s out_05_sphere_light/lab5_small_time_error.svg && test -s out_05_sphere_light/lab5_small_cone_n0016.png && test -s out_05_sphere_light/lab5_small_cone_n0016.pfm"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(lab05_sphere_light/driver_writes_outputs PROPERTIES
                         FAIL_REGULAR_EXPRESSION "NaN/Inf")
  endif()
  mclab_student_program_test(05_sphere_light)
endif()

# Lab 5's program measures against the course's reference (autograder/references/course/), not
# the student's own cone estimator: built with the catalogue's conePdf missing its 2π, it must
# report the cone's relMSE as large and the correct area estimator's as small; the solution's
# program, both as small. The mistake's program also has the reference commands, so that
# --check-course-references is seen to fail on a wrong estimator.
set(lab5Mistake ${PROJECT_SOURCE_DIR}/autograder/mistakes/05_sphere_light/cone-pdf-no-2pi/sphere_light.cpp)
if(MCLAB_BUILD_TESTS AND TARGET lab05_sphere_light_solution AND EXISTS ${lab5Mistake})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/05_sphere_light)
  add_executable(lab05_sphere_light_cone_pdf_no_2pi ${dir}/main.cpp ${dir}/integrators.cpp
                                                    ${lab5Mistake})
  target_include_directories(lab05_sphere_light_cone_pdf_no_2pi PRIVATE ${dir})
  target_link_libraries(lab05_sphere_light_cone_pdf_no_2pi PRIVATE lab_driver mclab_warnings)
  target_compile_definitions(lab05_sphere_light_cone_pdf_no_2pi PRIVATE
                             MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MCLAB_COURSE_REFERENCE_COMMANDS)
  set(script ${PROJECT_SOURCE_DIR}/tests/course_reference/lab5_program_test.sh)
  add_test(NAME lab05_sphere_light/course_reference_cone_pdf_no_2pi
           COMMAND sh ${script} $<TARGET_FILE:lab05_sphere_light_cone_pdf_no_2pi>
                   ${CMAKE_CURRENT_BINARY_DIR}/out_05_cone_pdf_no_2pi cone-wrong)
  add_test(NAME lab05_sphere_light/course_reference_solution
           COMMAND sh ${script} $<TARGET_FILE:lab05_sphere_light_solution>
                   ${CMAKE_CURRENT_BINARY_DIR}/out_05_course_solution correct)
  # The stored references' check refuses the wrong estimator's renders.
  add_test(NAME lab05_sphere_light/course_reference_check_refuses_a_wrong_render
           COMMAND sh -c "rm -rf out_05_check_wrong && mkdir out_05_check_wrong && ! $<TARGET_FILE:lab05_sphere_light_cone_pdf_no_2pi> --check-course-references '${PROJECT_SOURCE_DIR}' --quick --out out_05_check_wrong"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

mclab_lab_using(06 glossy glossy.cpp GIVEN integrators.cpp
                USES 02_stratify/stratify.cpp 03_sampling/sampling.cpp 04_area_light/area_light.cpp)

if(MCLAB_BUILD_TESTS)
  if(TARGET lab06_glossy_solution)
    add_test(NAME lab06_glossy/driver_writes_outputs
             COMMAND sh -c "rm -rf out_06_glossy && $<TARGET_FILE:lab06_glossy_solution> --quick --out out_06_glossy && test -s out_06_glossy/table.txt && test -s out_06_glossy/benchmark.svg && test -s out_06_glossy/section.json && test -s out_06_glossy/lab6_spheres_n0001.png && test -s out_06_glossy/lab6_spheres_n0016.pfm"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(lab06_glossy/driver_writes_outputs PROPERTIES
                         FAIL_REGULAR_EXPRESSION "NaN/Inf")
  endif()
  mclab_student_program_test(06_glossy)
endif()

# The course's reference images of the lab programs of labs 4-6 (autograder/references/course/,
# mc/course_reference.h). `cmake --build build/release --target mclab-course-references`
# regenerates them all with the solutions' programs (some minutes: 4096 samples a pixel at the
# full resolution). The tests render the --quick ones again and require them to match the stored
# files (mc/lab_reference.h states the tolerance): a change to a solution, a scene or the
# renderer that changes them fails until they are regenerated.
set(courseLabs 04_area_light 05_sphere_light 06_glossy)
set(courseCommands "")
foreach(lab ${courseLabs})
  if(TARGET lab${lab}_solution)
    list(APPEND courseCommands
         COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/course_references/${lab}
         COMMAND $<TARGET_FILE:lab${lab}_solution> --write-course-references ${PROJECT_SOURCE_DIR}
                 --out ${CMAKE_CURRENT_BINARY_DIR}/course_references/${lab})
    if(MCLAB_BUILD_TESTS)
      add_test(NAME lab${lab}/course_references_match_the_solution
               COMMAND sh -c "rm -rf out_${lab}_course_check && mkdir out_${lab}_course_check && $<TARGET_FILE:lab${lab}_solution> --check-course-references '${PROJECT_SOURCE_DIR}' --quick --out out_${lab}_course_check"
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      # The student's program does not write course references.
      add_test(NAME lab${lab}/student_program_refuses_course_reference_commands
               COMMAND sh -c "! $<TARGET_FILE:lab${lab}> --write-course-references /nonexistent --out out_${lab}_refuse"
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    endif()
  endif()
endforeach()
if(courseCommands)
  add_custom_target(mclab-course-references ${courseCommands}
                    COMMENT "Rendering the course references of labs 4-6 into autograder/references/course/"
                    VERBATIM)
endif()

# Labs 4 and 6: the solution's program measures every scene against the course's reference and
# writes its comparison figure; with a seed the course has no reference for, it says it fell
# back to its own render.
if(MCLAB_BUILD_TESTS)
  foreach(spec "04_area_light:lab4_quad lab4_disc lab4_triangle lab4_lights" "06_glossy:lab6_spheres")
    string(REPLACE ":" ";" parts "${spec}")
    list(GET parts 0 lab)
    list(GET parts 1 scenes)
    if(TARGET lab${lab}_solution)
      set(out out_${lab}_course)
      add_test(NAME lab${lab}/course_reference_used
               COMMAND sh -c "rm -rf ${out} && log=$($<TARGET_FILE:lab${lab}_solution> --quick --out ${out}) || exit 1; printf '%s\\n' \"$log\"; n=0; for s in ${scenes}; do test -s ${out}/compare_$s.png || { echo \"no compare_$s.png\"; exit 1; }; n=$((n + 1)); done; test \"$(printf '%s\\n' \"$log\" | grep -c 'reference: course')\" -eq $n"
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    endif()
  endforeach()
  if(TARGET lab06_glossy_solution)
    add_test(NAME lab06_glossy/course_reference_fallback_says_so
             COMMAND sh -c "rm -rf out_06_fallback && $<TARGET_FILE:lab06_glossy_solution> --quick --seed 7 --out out_06_fallback | grep -F 'reference: your own high-sample render (no course reference for this scene)'"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endif()

# The render cache end to end (labs/common/timed_render.h): a second run reuses every render, a
# changed scene or program re-renders exactly its own entries, a damaged entry is rendered again.
if(MCLAB_BUILD_TESTS AND TARGET lab04_area_light_solution AND TARGET lab05_sphere_light_solution)
  add_test(NAME render_cache/lab_renders_reused
           COMMAND sh ${PROJECT_SOURCE_DIR}/tests/render_cache/lab_renders_reused_test.sh
                   $<TARGET_FILE:lab04_area_light_solution> $<TARGET_FILE:lab05_sphere_light_solution>
                   ${PROJECT_SOURCE_DIR}/scenes ${CMAKE_CURRENT_BINARY_DIR}/render_cache_test)
endif()

# Every test of the lab programs is labelled `program` (ctest -L program).
get_property(lab_program_tests DIRECTORY PROPERTY TESTS)
if(lab_program_tests)
  set_tests_properties(${lab_program_tests} PROPERTIES LABELS program)
endif()
