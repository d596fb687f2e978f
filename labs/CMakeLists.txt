# The lab programs, one lab a manifest (autograder/labs/<lab>/lab.json; cmake/lab_manifest.cmake).
# Each lab is built twice when solutions/ has its files: `labNN_name` from the student's files in
# labs/, and `labNN_name_solution` from solutions/ (what the demo shows).
add_library(lab_driver STATIC common/driver.cpp common/slide_render.cpp common/timed_render.cpp)
target_link_libraries(lab_driver PUBLIC mc PRIVATE mclab_warnings)
# Each lab's student file, from the manifests ("04=labs/04_area_light/area_light.cpp;..."): the
# driver names the file to edit when a lab calls an earlier lab's function not written yet.
set(studentFiles "")
foreach(manifest ${MCLAB_LAB_MANIFESTS})
  mclab_manifest_lab(lab ${manifest})
  mclab_manifest_list(files ${manifest} student_files)
  list(GET files 0 first)
  string(SUBSTRING ${lab} 0 2 number)
  list(APPEND studentFiles "${number}=labs/${lab}/${first}")
endforeach()
string(REPLACE ";" "," studentFiles "${studentFiles}")
target_compile_definitions(lab_driver PRIVATE MCLAB_STUDENT_FILES="${studentFiles}")

# The programs of the lab of `manifest`: main.cpp and the sources mclab_lab_sources lists.
# `labNN_name` links the student's copies from labs/, `labNN_name_solution` the solutions' copies
# (their headers stay in labs/). Only the solution's program writes and checks the course's
# reference images.
function(mclab_lab_programs manifest)
  mclab_manifest_lab(lab ${manifest})
  mclab_manifest_list(courseReferences ${manifest} program course_references)
  set(main ${CMAKE_CURRENT_SOURCE_DIR}/${lab}/main.cpp)
  mclab_lab_sources(student includes ${lab} STUDENT)
  mclab_lab_sources(solution includes ${lab} SOLUTION)
  add_executable(lab${lab} ${main} ${student})
  set(targets lab${lab})
  if(solution)
    add_executable(lab${lab}_solution ${main} ${solution})
    list(APPEND targets lab${lab}_solution)
    if(courseReferences)
      target_compile_definitions(lab${lab}_solution PRIVATE MCLAB_COURSE_REFERENCE_COMMANDS)
    endif()
  endif()
  foreach(t ${targets})
    target_include_directories(${t} PRIVATE ${includes})
    target_link_libraries(${t} PRIVATE lab_driver mclab_warnings)
    # The driver finds scenes/ and the course references from here.
    target_compile_definitions(${t} PRIVATE MCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()

# The tests of the lab's programs:
# - the student's own program either runs to the end and writes its demo section (the lab is
#   done), or stops with the message naming the function still to write (the skeleton); a crash,
#   or a failure with any other message, fails;
# - the solution's program writes every file of "program": "outputs", with no NaN/Inf in its log
#   and every rejection-sampler draw counted;
# - with "course_references": the solution's --quick renders match the stored course references,
#   it writes compare_<scene>.png and says "reference: course" for each listed scene, and the
#   student's program refuses the reference commands.
# A lab's own further tests of its program are in autograder/labs/<lab>/program_tests.cmake.
function(mclab_lab_program_tests manifest)
  mclab_manifest_lab(lab ${manifest})
  mclab_manifest_list(outputs ${manifest} program outputs)
  mclab_manifest_list(courseReferences ${manifest} program course_references)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/student_${lab})
  add_test(NAME lab${lab}/student_program_runs
           COMMAND sh -c "rm -rf '${out}'; log=$($<TARGET_FILE:lab${lab}> --quick --out '${out}' 2>&1); rc=$?; printf '%s\\n' \"$log\"; if [ $rc -eq 0 ]; then test -s '${out}/section.json'; else printf '%s' \"$log\" | grep -q 'is not implemented yet'; fi")
  if(NOT TARGET lab${lab}_solution)
    return()
  endif()
  set(checks "")
  foreach(file ${outputs})
    string(APPEND checks " && test -s out_${lab}/${file}")
  endforeach()
  add_test(NAME lab${lab}/driver_writes_outputs
           COMMAND sh -c "rm -rf out_${lab} && $<TARGET_FILE:lab${lab}_solution> --quick --out out_${lab}${checks}"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(lab${lab}/driver_writes_outputs PROPERTIES
                       FAIL_REGULAR_EXPRESSION "NaN/Inf;could not count")
  if(courseReferences)
    add_test(NAME lab${lab}/course_references_match_the_solution
             COMMAND sh -c "rm -rf out_${lab}_course_check && mkdir out_${lab}_course_check && $<TARGET_FILE:lab${lab}_solution> --check-course-references '${PROJECT_SOURCE_DIR}' --quick --out out_${lab}_course_check"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    add_test(NAME lab${lab}/student_program_refuses_course_reference_commands
             COMMAND sh -c "! $<TARGET_FILE:lab${lab}> --write-course-references /nonexistent --out out_${lab}_refuse"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    string(JOIN " " scenes ${courseReferences})
    set(o out_${lab}_course)
    add_test(NAME lab${lab}/course_reference_used
             COMMAND sh -c "rm -rf ${o} && log=$($<TARGET_FILE:lab${lab}_solution> --quick --out ${o}) || exit 1; printf '%s\\n' \"$log\"; n=0; for s in ${scenes}; do test -s ${o}/compare_$s.png || { echo \"no compare_$s.png\"; exit 1; }; n=$((n + 1)); done; test \"$(printf '%s\\n' \"$log\" | grep -c 'reference: course')\" -eq $n"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endfunction()

# The course's reference images of the lab programs (autograder/references/course/,
# mc/course_reference.h). `cmake --build build/release --target mclab-course-references`
# regenerates them all with the solutions' programs (some minutes: 4096 samples a pixel at the
# full resolution). The tests render the --quick ones again and require them to match the stored
# files (mc/lab_reference.h states the tolerance): a change to a solution, a scene or the
# renderer that changes them fails until they are regenerated.
set(courseCommands "")
foreach(manifest ${MCLAB_LAB_MANIFESTS})
  mclab_lab_programs(${manifest})
  mclab_manifest_lab(lab ${manifest})
  mclab_manifest_list(courseReferences ${manifest} program course_references)
  if(courseReferences AND TARGET lab${lab}_solution)
    list(APPEND courseCommands
         COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/course_references/${lab}
         COMMAND $<TARGET_FILE:lab${lab}_solution> --write-course-references ${PROJECT_SOURCE_DIR}
                 --out ${CMAKE_CURRENT_BINARY_DIR}/course_references/${lab})
  endif()
  if(MCLAB_BUILD_TESTS)
    mclab_lab_program_tests(${manifest})
    get_filename_component(judgeDir ${manifest} DIRECTORY)
    include(${judgeDir}/program_tests.cmake OPTIONAL)
  endif()
endforeach()
if(courseCommands)
  add_custom_target(mclab-course-references ${courseCommands}
                    COMMENT "Rendering the course references of the lab programs into autograder/references/course/"
                    VERBATIM)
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
