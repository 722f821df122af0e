# sleigh: a real-time simulation service for nonholonomic sleighs.
#
# Layers (Drake's rule: no cycles, tests last):
#   sleigh::models  pure computation: dynamics, integration, control (Eigen, SUNDIALS)
#   sleigh::idl     idlc-generated C types, compiled once
#   server/, client/ programs and adapters (DDS, JSON, logging live only here)
cmake_minimum_required(VERSION 3.16)
project(sleigh VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SLEIGH_WERROR "Treat compiler warnings as errors" OFF)
option(SLEIGH_BUILD_TESTS "Build the test suite" ON)
# The libFuzzer targets of tests/fuzz (clang only, a build directory of its own: tests/fuzz/run.sh).
# Everything is then built with AddressSanitizer, UndefinedBehaviorSanitizer (any report aborts)
# and libFuzzer's coverage instrumentation; the main gcc build is unaffected.
option(SLEIGH_FUZZ "Build the fuzz targets with sanitizers (clang)" OFF)
if(SLEIGH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SLEIGH_FUZZ needs clang (CXX=clang++ CC=clang), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_library(sleigh_warnings INTERFACE)
target_compile_options(sleigh_warnings INTERFACE -Wall -Wextra $<$<BOOL:${SLEIGH_WERROR}>:-Werror>)
add_library(sleigh::warnings ALIAS sleigh_warnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode kinsol nvecserial sunmatrixdense sunlinsoldense sunnonlinsolfixedpoint)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(models)
add_subdirectory(idl)
add_subdirectory(client)
add_subdirectory(server)

if(SLEIGH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(SLEIGH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
