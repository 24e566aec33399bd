# One folder of tests per module; each folder's CMakeLists.txt uses ofn_test()/ofn_bench().
# The tests' own helper headers (tests/**/*.h), included as "tests/...", for every test.
file(GLOB_RECURSE test_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(FILTER test_headers EXCLUDE REGEX "/fuzz/")
ofn_library(testsupport INTERFACE HEADERS ${test_headers} DEPS ofn::core)
file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt
     AND NOT child STREQUAL "fuzz")
    # The ASan subset build (OFN_ASAN_SUBSET) reads only the folders with an ASAN-marked test.
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt text)
    if(NOT OFN_ASAN_SUBSET OR text MATCHES "ASAN")
      add_subdirectory(${child})
    endif()
  endif()
endforeach()
# The fuzz targets' corpus replays (and, with OFN_FUZZ, the libFuzzer executables).
add_subdirectory(fuzz)
