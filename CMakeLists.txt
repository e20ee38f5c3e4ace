cmake_minimum_required(VERSION 3.25)
# C is needed: PCL's config pulls in VTK, which asks for MPI's C target.
project(smx VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")

find_program(SMX_CCACHE ccache)
if(SMX_CCACHE)
  # The sloppiness lets ccache cache the sources built with a precompiled header (ccache's manual,
  # "Precompiled headers"); ccache 4.7 takes it from the environment only.
  set(CMAKE_C_COMPILER_LAUNCHER env CCACHE_SLOPPINESS=pch_defines,time_macros ${SMX_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER env CCACHE_SLOPPINESS=pch_defines,time_macros ${SMX_CCACHE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(SMX_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)

option(SMX_BUILD_TESTS "Build the tests" ON)
option(SMX_BUILD_BENCH "Build the benchmarks" ON)
# The fuzz build (tools/fuzz/run.sh): clang, sanitizers, only the messages, the framework and tests/fuzz.
option(SMX_FUZZ "Build the libFuzzer targets only (clang)" OFF)
if(SMX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SMX_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSMX_FUZZ=ON")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

include(cmake/SmxIdl.cmake)
include(cmake/SmxTargets.cmake)

add_subdirectory(idl)
add_subdirectory(framework)
if(SMX_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(perception)
add_subdirectory(components)
add_subdirectory(datasets)
add_subdirectory(tools)
# The tools' many sources in batches (cmake/SmxTargets.cmake): they share CLI11, nlohmann-json and the
# framework's headers (the smx tool: 16 s of CPU instead of 88 s).
smx_unity_build(smx smx_eval)

if(SMX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
