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
