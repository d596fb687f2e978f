cmake_minimum_required(VERSION 3.22)
project(mclab LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MCLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCLAB_BUILD_TESTS "Build the Catch2 tests" ON)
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
# stb_image_write.h (and stb_image.h, for the tests) are vendored: third_party/README.md.
set(STB_INCLUDE_DIR ${PROJECT_SOURCE_DIR}/third_party)

if(MCLAB_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
endif()

add_subdirectory(common)
add_subdirectory(apps)
add_subdirectory(labs)
add_subdirectory(autograder)
add_subdirectory(tools)
if(MCLAB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(MCLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
