# Shared build helpers: warnings, module libraries, tests and benchmarks.

set(OFN_WARNINGS -Wall -Wextra -Wpedantic -Wnon-virtual-dtor -Woverloaded-virtual)
# GCC 12 reports false -Wrestrict positives inside std::string concatenation at -O3 (GCC bug
# 105329); the warning is off for GCC only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND OFN_WARNINGS -Wno-restrict)
endif()

# ofn_warnings(TARGET): the project's warning set (and -Werror when OFN_WERROR is on).
function(ofn_warnings target)
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${OFN_WARNINGS}>)
  if(OFN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ofn_library(NAME SOURCES ... [DEPS ...] [PRIVATE_DEPS ...]): a module library ofn_NAME with
# the alias ofn::NAME. Headers are included from the source root: #include "vehicle/rmax.h".
function(ofn_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ofn_${name} ${A_SOURCES})
  add_library(ofn::${name} ALIAS ofn_${name})
  target_include_directories(ofn_${name} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(ofn_${name} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  ofn_warnings(ofn_${name})
endfunction()

# ofn_test(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s]): a GoogleTest executable whose
# tests are registered with ctest. Label slow ones "slow".
function(ofn_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE OFN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             OFN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ofn_warnings(${name})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  set(labels ${A_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  # Each build folder's tests use its own TMPDIR (tests/test_tmp.h puts each test process in
  # its own folder below it), so suites in two build folders can run at once.
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/tmp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS "${labels}" TIMEOUT ${A_TIMEOUT}
                       ENVIRONMENT "TMPDIR=${PROJECT_BINARY_DIR}/tmp"
                       DISCOVERY_TIMEOUT 60)
endfunction()

# ofn_bench(NAME SOURCES ... LIBS ...): a Google Benchmark program (not run by ctest).
function(ofn_bench name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT OFN_BUILD_BENCH)
    return()
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE OFN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ofn_warnings(${name})
endfunction()
