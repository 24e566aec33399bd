cmake_minimum_required(VERSION 3.25)
project(ofnsim VERSION 0.1.0 LANGUAGES C CXX)

# Release unless asked otherwise: anything timed is Release.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OFN_WERROR "Treat warnings as errors (on in CI)" OFF)
option(OFN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OFN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(OFN_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(OFN_ASAN_SUBSET "Build only the test executables marked ASAN (cmake/OfnHelpers.cmake ofn_test)" OFF)
option(OFN_TEST_UNITY "Compile each test executable's files a few at a time as one unit (faster builds)" ON)
set(OFN_TEST_UNITY_BATCH 8 CACHE STRING "files per unit of a test executable's unity build")
set(OFN_TEST_OPT "-O1" CACHE STRING "optimisation of the test executables' own files in a Release build ('' for the build type's)")
set(OFN_SANITIZE "" CACHE STRING "Sanitizers: '', 'undefined', 'address', 'address,undefined' or 'thread'")

if(OFN_SANITIZE)
  add_compile_options(-fsanitize=${OFN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${OFN_SANITIZE})
endif()

include(cmake/OfnHelpers.cmake)
include(cmake/OfnDependencies.cmake)

# Modules, in dependency order: the ground floor (core) first, the top floor (sim: kernel,
# render, app) last. The graph is written to build/module_graph.md and checked against
# docs/architecture.md by the test ArchitectureDocs.ModuleGraphIsTheBuilds.
add_subdirectory(core)
add_subdirectory(scenes)
add_subdirectory(vehicle)
add_subdirectory(sensors)
add_subdirectory(guidance)
add_subdirectory(sim)
ofn_write_module_graph(${PROJECT_BINARY_DIR}/module_graph.md)

if(OFN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python package (python/, docs/python.md): on by default when pybind11, Python 3's headers
# and numpy are found; off in the ASan subset and TSan builds (an extension module under them
# needs the runtime preloaded into python, and no test of those jobs uses it).
include(cmake/OfnPython.cmake)
if(OFN_PYTHON)
  add_subdirectory(python)
endif()
if(OFN_FUZZ AND NOT OFN_BUILD_TESTS)
  add_subdirectory(tests/fuzz)  # otherwise tests/CMakeLists.txt adds it
endif()
