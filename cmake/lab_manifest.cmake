# The labs' manifests, read at configure time. Each lab's autograder/labs/<NN_name>/lab.json is
# the one list of its facts: the student's files, the earlier labs' files it uses, its given
# sources, its program's outputs and course references, its judge's sources and tests
# (docs/adding-a-lab.md). CMake builds the lab's programs, probes' judges and tests from it; the
# grader, the release and the Gradescope tools read the same file.

# Every lab's manifest, in lab order.
file(GLOB MCLAB_LAB_MANIFESTS CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/autograder/labs/[0-9][0-9]_*/lab.json)
list(SORT MCLAB_LAB_MANIFESTS)
foreach(manifest ${MCLAB_LAB_MANIFESTS})
  # An edited manifest configures the build again.
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${manifest})
endforeach()

# mclab_manifest_lab(<var> <manifest>): the lab's folder name ("04_area_light"), which must be
# the manifest's "lab".
function(mclab_manifest_lab var manifest)
  get_filename_component(dir ${manifest} DIRECTORY)
  get_filename_component(lab ${dir} NAME)
  file(READ ${manifest} json)
  string(JSON declared ERROR_VARIABLE problem GET "${json}" lab)
  if(problem OR NOT declared STREQUAL lab)
    message(FATAL_ERROR "${manifest}: \"lab\" must be \"${lab}\", the name of its folder")
  endif()
  set(${var} ${lab} PARENT_SCOPE)
endfunction()

# mclab_manifest_list(<var> <manifest> <key> [<key> ...]): the list of strings at that key path
# as a CMake list; empty where the manifest has no such key.
function(mclab_manifest_list var manifest)
  file(READ ${manifest} json)
  set(items "")
  string(JSON type ERROR_VARIABLE missing TYPE "${json}" ${ARGN})
  if(NOT missing)
    if(NOT type STREQUAL "ARRAY")
      message(FATAL_ERROR "${manifest}: \"${ARGN}\" must be a list of strings, e.g. [\"a.cpp\"]")
    endif()
    string(JSON count LENGTH "${json}" ${ARGN})
    if(count GREATER 0)
      math(EXPR last "${count} - 1")
      foreach(i RANGE ${last})
        string(JSON item GET "${json}" ${ARGN} ${i})
        list(APPEND items ${item})
      endforeach()
    endif()
  endif()
  set(${var} "${items}" PARENT_SCOPE)
endfunction()

# mclab_lab_sources(<sources> <includes> <lab> STUDENT|SOLUTION): the sources of lab <lab>'s code
# beside its main.cpp, from its manifest: its given sources, its student files and the earlier
# labs' files it uses, the student's copies from labs/ or the reference solutions' from
# solutions/; and the folders their headers are in. <sources> is empty when a solution file is
# missing (a student release has no solutions/).
function(mclab_lab_sources sourcesVar includesVar lab variant)
  set(manifest ${PROJECT_SOURCE_DIR}/autograder/labs/${lab}/lab.json)
  mclab_manifest_list(studentFiles ${manifest} student_files)
  mclab_manifest_list(given ${manifest} given)
  mclab_manifest_list(uses ${manifest} uses)
  set(labsDir ${PROJECT_SOURCE_DIR}/labs)
  set(from ${labsDir})
  if(variant STREQUAL "SOLUTION")
    set(from ${PROJECT_SOURCE_DIR}/solutions)
  endif()
  set(sources "")
  set(includes ${labsDir}/${lab})
  foreach(file ${given})
    list(APPEND sources ${labsDir}/${lab}/${file})
  endforeach()
  foreach(file ${studentFiles})
    list(APPEND sources ${from}/${lab}/${file})
  endforeach()
  foreach(file ${uses})
    list(APPEND sources ${from}/${file})
    get_filename_component(usedDir ${labsDir}/${file} DIRECTORY)
    list(APPEND includes ${usedDir})
  endforeach()
  foreach(file ${sources})
    if(NOT EXISTS ${file})
      set(sources "")
      break()
    endif()
  endforeach()
  set(${sourcesVar} "${sources}" PARENT_SCOPE)
  set(${includesVar} "${includes}" PARENT_SCOPE)
endfunction()
