# The lab programs. Each lab is built twice when solutions/ is present: `labNN_name` from the
# student's file in labs/, and `labNN_name_solution` from solutions/ (what the demo shows).
add_library(lab_driver STATIC common/driver.cpp)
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
    add_test(NAME lab${lab}/skeleton_says_not_implemented
             COMMAND $<TARGET_FILE:lab${lab}> --quick --out ${CMAKE_CURRENT_BINARY_DIR}/skeleton_${lab})
    set_tests_properties(lab${lab}/skeleton_says_not_implemented PROPERTIES
                         PASS_REGULAR_EXPRESSION "is not implemented yet: write it in labs/${lab}/")
  endforeach()
endif()
