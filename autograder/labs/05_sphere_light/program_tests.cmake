# Lab 5's program measures against the course's reference (autograder/references/course/), not
# the student's own cone estimator: built with the catalogue's conePdf missing its 2π, it must
# report the cone's relMSE as large and the correct area estimator's as small; the solution's
# program, both as small. The mistake's program also has the reference commands, so that
# --check-course-references is seen to fail on a wrong estimator. The mistake's file is the
# catalogue entry's patch of its base, written by check_submission into the build tree. (Included
# by labs/CMakeLists.txt with that folder current.)
set(lab5MistakeEntry ${PROJECT_SOURCE_DIR}/autograder/mistakes/05_sphere_light/cone-pdf-no-2pi)
if(TARGET lab05_sphere_light_solution AND EXISTS ${lab5MistakeEntry}/expect.json)
  file(READ ${lab5MistakeEntry}/expect.json lab5MistakeExpect)
  string(JSON lab5MistakeBase GET "${lab5MistakeExpect}" base)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${lab5MistakeEntry}/expect.json)
  set(lab5MistakeDir ${CMAKE_CURRENT_BINARY_DIR}/cone-pdf-no-2pi)
  set(lab5Mistake ${lab5MistakeDir}/sphere_light.cpp)
  add_custom_command(OUTPUT ${lab5Mistake}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${lab5MistakeDir}
                     COMMAND check_submission --root ${PROJECT_SOURCE_DIR} --case ${lab5MistakeEntry}
                             --write-submission ${lab5MistakeDir}
                     DEPENDS check_submission ${lab5MistakeEntry}/expect.json
                             ${PROJECT_SOURCE_DIR}/${lab5MistakeBase}
                     COMMENT "Patching ${lab5MistakeBase} into the catalogue's cone-pdf-no-2pi")
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/05_sphere_light)
  mclab_manifest_list(given ${manifest} given)
  list(TRANSFORM given PREPEND ${dir}/)
  add_executable(lab05_sphere_light_cone_pdf_no_2pi ${dir}/main.cpp ${given} ${lab5Mistake})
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
