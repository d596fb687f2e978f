cmake_minimum_required(VERSION 3.22)
project(mclab LANGUAGES CXX)

# find_package(Boost) reads Boost's own BoostConfig.cmake (Debian, Ubuntu and Homebrew ship it), not
# CMake's FindBoost, which CMake 3.30 and newer warn about.
if(POLICY CMP0167)
  cmake_policy(SET CMP0167 NEW)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MCLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCLAB_BUILD_TESTS "Build the Catch2 tests (where Catch2 3 or 2 is found)" ON)
option(MCLAB_BUILD_BENCH "Build the benchmarks in bench/" ON)

# Warnings apply to mclab's own targets only, never to system headers.
add_library(mclab_warnings INTERFACE)
target_compile_options(mclab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(MCLAB_SANITIZE)
  target_compile_options(mclab_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(mclab_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
# stb_image_write.h (and stb_image.h, for the tests) are vendored in third_party/stb/
# (third_party/README.md); mc puts third_party/ on its include path. STB_INCLUDE_DIR, which
# autograder/CMakeLists.txt lists among the include folders of the probes the grader compiles,
# stays empty: no probe includes stb, and the user that student code is compiled as may not be
# able to search the source tree (the compiler stops at an include folder it cannot search).
set(STB_INCLUDE_DIR "")

# The tests build against Catch2 3 where the system has it, else Catch2 2; tests/catch/mclab_catch.h
# hides the difference, and every test links mclab_catch2. Without either the rest still builds
# (./mclab demo and ./mclab grade need no Catch2); MCLAB_TESTS_BUILT tells ./mclab which it was.
if(MCLAB_BUILD_TESTS)
  find_package(Catch2 3 QUIET)
  if(NOT Catch2_FOUND)
    find_package(Catch2 2 QUIET)
  endif()
  if(Catch2_FOUND)
    add_library(mclab_catch2 INTERFACE)
    target_include_directories(mclab_catch2 INTERFACE ${PROJECT_SOURCE_DIR}/tests/catch)
    target_compile_definitions(mclab_catch2 INTERFACE MCLAB_CATCH2_MAJOR=${Catch2_VERSION_MAJOR})
    # One main() for every test program: Catch2 3's own, or Catch2 2's compiled once
    # (tests/catch/catch_main.cpp); the linker takes it from the archive, as nothing else
    # defines main().
    if(Catch2_VERSION VERSION_GREATER_EQUAL 3)
      target_link_libraries(mclab_catch2 INTERFACE Catch2::Catch2WithMain)
    else()
      add_library(mclab_catch2_main STATIC ${PROJECT_SOURCE_DIR}/tests/catch/catch_main.cpp)
      target_include_directories(mclab_catch2_main PRIVATE ${PROJECT_SOURCE_DIR}/tests/catch)
      target_compile_definitions(mclab_catch2_main PRIVATE MCLAB_CATCH2_MAJOR=${Catch2_VERSION_MAJOR})
      target_link_libraries(mclab_catch2_main PUBLIC Catch2::Catch2)
      target_link_libraries(mclab_catch2 INTERFACE mclab_catch2_main Catch2::Catch2)
    endif()
    # g++ 13 and newer: -Wdangling-reference misfires on a reference bound to an entry of a static
    # table that is looked up with a temporary key (named() in
    # autograder/labs/05_sphere_light/test_exact.cpp); off for the tests alone.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 13)
      target_compile_options(mclab_catch2 INTERFACE -Wno-dangling-reference)
    endif()
    # Catch.cmake (catch_discover_tests) sits beside Catch2Config.cmake in both versions.
    list(APPEND CMAKE_MODULE_PATH ${Catch2_DIR})
    enable_testing()
    include(Catch)
    message(STATUS "Tests: Catch2 ${Catch2_VERSION} (${Catch2_DIR})")
  else()
    message(STATUS "Tests: not built, no Catch2 3 or 2 found (./mclab test installs it)")
    set(MCLAB_BUILD_TESTS OFF)
  endif()
endif()
set(MCLAB_TESTS_BUILT ${MCLAB_BUILD_TESTS} CACHE INTERNAL "whether this configure found Catch2 and built the tests")

include(cmake/lab_manifest.cmake)
include(cmake/demo_benchmarks.cmake)

add_subdirectory(common)
add_subdirectory(apps)
add_subdirectory(labs)
add_subdirectory(autograder)
add_subdirectory(tools)
# The benchmarks before the tests: the browser test runs three of them (tests/browser/).
if(MCLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MCLAB_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# mclab-demo-programs: only what ./mclab demo runs, so a first demo builds no test, catalogue or
# other benchmark. Each lab's driver (the reference solution's where solutions/ has it, as the
# demo runs it), the demo app, and the time-against-error benchmarks that ./mclab demo runs
# (run_lab_drivers in ./mclab names the same three).
add_custom_target(mclab-demo-programs)
add_dependencies(mclab-demo-programs mclab-demo)
file(GLOB mclab_lab_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/labs/[0-9][0-9]_*)
foreach(dir ${mclab_lab_dirs})
  get_filename_component(lab ${dir} NAME)
  if(TARGET lab${lab}_solution)
    add_dependencies(mclab-demo-programs lab${lab}_solution)
  elseif(TARGET lab${lab})
    add_dependencies(mclab-demo-programs lab${lab})
  endif()
endforeach()
foreach(bench mclab-bench-integrate mclab-bench-disc mclab-bench-area-light)
  if(TARGET ${bench})
    add_dependencies(mclab-demo-programs ${bench})
  endif()
endforeach()
