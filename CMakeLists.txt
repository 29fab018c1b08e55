# ccert: constraint compatibility certifier. One library per folder (DESIGN.md §5):
# cli → reports → analyzer → reachability → constraints → model, dependencies pointing down.
# Third-party libraries are private to the folder that uses them.
cmake_minimum_required(VERSION 3.22)
project(ccert VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CCERT_WERROR "Treat warnings as errors (on in CI)" OFF)
option(CCERT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CCERT_BUILD_TESTS "Build the tests" ON)
option(CCERT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CCERT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

include(GNUInstallDirs)
include(cmake/ccert_options.cmake)

# Every include starts at the repository root: #include "model/robot_model.h".
add_subdirectory(model)
add_subdirectory(constraints)
add_subdirectory(reachability)
add_subdirectory(controller)
add_subdirectory(analyzer)
add_subdirectory(reports)
# The command line composes every library: the `ccert` executable.
add_subdirectory(cli)
include(cmake/ccert_install.cmake)

if(CCERT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CCERT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
