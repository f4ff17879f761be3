cmake_minimum_required(VERSION 3.25)
project(exgrasp VERSION 0.4.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# How much debug information RelWithDebInfo builds carry: full (-g), or lines (-g1:
# files and lines in stack traces and sanitizer reports, no variables; about 15% less
# compile time, which CI takes: .ci/run sets DEBUG_INFO=lines).
set(EXG_DEBUG_INFO full CACHE STRING "debug information of RelWithDebInfo builds: full (-g) or lines (-g1)")
set_property(CACHE EXG_DEBUG_INFO PROPERTY STRINGS full lines)
if(EXG_DEBUG_INFO STREQUAL "lines")
  foreach(lang C CXX)
    string(REGEX REPLACE "(^| )-g( |$)" "\\1-g1\\2" CMAKE_${lang}_FLAGS_RELWITHDEBINFO "${CMAKE_${lang}_FLAGS_RELWITHDEBINFO}")
  endforeach()
elseif(NOT EXG_DEBUG_INFO STREQUAL "full")
  message(FATAL_ERROR "EXG_DEBUG_INFO is '${EXG_DEBUG_INFO}': expected full or lines")
endif()
# The benchmarks' programs (bench/); the sanitizer builds leave them out.
option(EXG_BENCH "build the benchmarks' programs in bench/" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Everything lands in build/bin and build/lib so plugins and tools find each other.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(EXG_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/exg_plugins)

find_package(CycloneDDS REQUIRED)
# Cyclone's shared-memory transport; Debian's CycloneDDSConfig.cmake does not find it itself.
find_package(iceoryx_binding_c REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(GTest REQUIRED)

# Warnings for our own targets only (generated C from idlc stays quiet).
add_library(exg_warnings INTERFACE)
target_compile_options(exg_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-missing-field-initializers>)

# Paths baked into the runtime so a build tree works without installing.
add_compile_definitions(
  EXG_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  EXG_PLUGIN_DIR="${EXG_PLUGIN_DIR}"
  EXG_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

include(cmake/exg_component.cmake)

add_subdirectory(idl)
add_subdirectory(runtime)
find_package(mujoco REQUIRED)
find_package(Eigen3 REQUIRED)
add_subdirectory(planners)
add_subdirectory(components)
add_subdirectory(tools)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)

# libFuzzer targets: a clang build of their own (scripts/fuzz.sh, `make fuzz`).
option(EXG_FUZZ "build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(EXG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
