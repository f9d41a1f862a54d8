cmake_minimum_required(VERSION 3.20)
project(beltlab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(BELTLAB_NATIVE "compile for this machine's CPU (-march=native)" ON)
if(BELTLAB_NATIVE)
  add_compile_options($<$<CONFIG:Release>:-march=native>)
endif()
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
option(BELTLAB_FUZZ "build the libFuzzer targets (clang): all code with ASan and UBSan" OFF)
if(BELTLAB_FUZZ)
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# Code version, echoed into every results file.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE BELTLAB_GIT_VERSION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BELTLAB_GIT_VERSION)
  set(BELTLAB_GIT_VERSION "unknown")
endif()
configure_file(fullmodel/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/beltlab/version.hpp @ONLY)

add_subdirectory(fullmodel)
add_subdirectory(batch)
add_subdirectory(calibration)
add_subdirectory(baselines)
add_subdirectory(studies)
add_subdirectory(cli)

if(BELTLAB_FUZZ)
  add_subdirectory(fuzz)
endif()


enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
