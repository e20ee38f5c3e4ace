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
  set(CMAKE_C_COMPILER_LAUNCHER ${SMX_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SMX_CCACHE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(SMX_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)

option(SMX_BUILD_TESTS "Build the tests" ON)
option(SMX_BUILD_BENCH "Build the benchmarks" ON)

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
add_subdirectory(components)
add_subdirectory(tools)

if(SMX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
