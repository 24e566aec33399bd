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

# ofn_library(NAME SOURCES ... [HEADERS ...] [DEPS ...] [PRIVATE_DEPS ...] [INTERFACE]): a module
# library ofn_NAME with the alias ofn::NAME. Its public headers are HEADERS (default: every *.h
# of the calling folder). They are included by their path from the source root
# (#include "vehicle/rmax.h"), but only through a staging folder that holds this library's own
# headers (build/include/ofn_NAME/..., symlinks): a target sees the headers of the libraries it
# links and no others, so an include of an undeclared module fails to compile. DEPS are PUBLIC,
# PRIVATE_DEPS private. INTERFACE makes a header-only library. Every library and its DEPS are
# recorded for the module graph (ofn_write_module_graph).
function(ofn_library name)
  cmake_parse_arguments(A "INTERFACE" "" "SOURCES;HEADERS;DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT A_HEADERS)
    file(GLOB A_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  endif()
  set(stage ${PROJECT_BINARY_DIR}/include/ofn_${name})
  file(REMOVE_RECURSE ${stage})
  foreach(h ${A_HEADERS})
    get_filename_component(abs ${h} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${abs})
    get_filename_component(dir ${stage}/${rel} DIRECTORY)
    file(MAKE_DIRECTORY ${dir})
    file(CREATE_LINK ${abs} ${stage}/${rel} SYMBOLIC)
  endforeach()
  if(A_INTERFACE)
    add_library(ofn_${name} INTERFACE)
    target_include_directories(ofn_${name} INTERFACE ${stage})
    target_link_libraries(ofn_${name} INTERFACE ${A_DEPS})
  else()
    add_library(ofn_${name} ${A_SOURCES})
    target_include_directories(ofn_${name} PUBLIC ${stage})
    target_link_libraries(ofn_${name} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
    ofn_warnings(ofn_${name})
  endif()
  add_library(ofn::${name} ALIAS ofn_${name})
  set(mods)
  foreach(d ${A_DEPS} ${A_PRIVATE_DEPS})
    if(d MATCHES "^ofn::(.*)$")
      list(APPEND mods ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY OFN_MODULES ${name})
  # The module's folder: that of its first source (or header).
  list(GET A_SOURCES 0 first)
  if(NOT first)
    list(GET A_HEADERS 0 first)
  endif()
  get_filename_component(first ${first} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  get_filename_component(first_dir ${first} DIRECTORY)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${first_dir})
  set_property(GLOBAL PROPERTY OFN_MODULE_FOLDER_${name} ${folder})
  set_property(GLOBAL PROPERTY OFN_MODULE_DEPS_${name} "${mods}")
endfunction()

# ofn_write_module_graph(FILE): the module graph as a Markdown table (module, folder, the
# modules it links), in the order the modules were added. tests check it against
# docs/architecture.md, so the documented graph cannot drift from the build.
function(ofn_write_module_graph file)
  get_property(mods GLOBAL PROPERTY OFN_MODULES)
  set(text "| module | folder | links (ofn::) |\n|---|---|---|\n")
  foreach(m ${mods})
    get_property(folder GLOBAL PROPERTY OFN_MODULE_FOLDER_${m})
    if(folder MATCHES "^tests")
      continue()
    endif()
    get_property(deps GLOBAL PROPERTY OFN_MODULE_DEPS_${m})
    list(JOIN deps ", " d)
    if(NOT d)
      set(d "-")
    endif()
    string(APPEND text "| ${m} | `${folder}/` | ${d} |\n")
  endforeach()
  file(WRITE ${file} "${text}")
endfunction()

# ofn_test(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s] [ASAN]): a GoogleTest executable
# whose tests are registered with ctest. Label slow ones "slow". ASAN puts the executable in the
# AddressSanitizer subset: a build with OFN_ASAN_SUBSET=ON (scripts/test.sh's ASan job) builds and
# registers only the executables marked ASAN (the parsers, files, processes, the kernel, the
# solvers' and the plug-in ABI's memory handling), not the closed-loop studies, which the other
# jobs run. ASAN_SKIP Suite.Name ... leaves those tests of an ASAN executable out of that subset
# (they are not registered there; every other build registers them): whole closed-loop flights
# whose code the subset's shorter flights already cover, so the ASan job is not spent on them
# twice (the UBSan job runs them), and one test after which LeakSanitizer's own tracer crashed
# (tests/render/CMakeLists.txt).
function(ofn_test name)
  cmake_parse_arguments(A "ASAN" "TIMEOUT" "SOURCES;LIBS;LABELS;ASAN_SKIP" ${ARGN})
  if(OFN_ASAN_SUBSET AND NOT A_ASAN)
    return()
  endif()
  add_executable(${name} ${A_SOURCES})
  # A test executable's files are compiled a few at a time as one unit (CMake's unity build):
  # each file alone spends most of its compile time parsing GoogleTest, Eigen and the project's
  # headers again. Their file-local helpers must therefore have distinct names within an
  # executable. OFN_TEST_UNITY=OFF compiles them one by one.
  # The tests' own code is compiled at OFN_TEST_OPT (-O1) in a Release build: what they exercise
  # is in the libraries, which keep -O3, and -O3 on the test files themselves cost a third more
  # compile time (measured: 57 test files, 508 s at -O3, 347 s at -O1).
  if(OFN_TEST_OPT)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:${OFN_TEST_OPT}>)
  endif()
  if(OFN_TEST_UNITY)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${OFN_TEST_UNITY_BATCH})
  endif()
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest_main GTest::gmock)
  # A mesh load starts the helper program (scenes/CMakeLists.txt): built with every test.
  add_dependencies(${name} ofnsim-mesh-import)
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
  target_link_libraries(${name} PRIVATE ofn::testsupport)
  set(filter)
  if(OFN_ASAN_SUBSET AND A_ASAN_SKIP)
    list(JOIN A_ASAN_SKIP ":" skip)
    set(filter TEST_FILTER "-${skip}")
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} ${filter}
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
  target_link_libraries(${name} PRIVATE ${A_LIBS} ofn::testsupport benchmark::benchmark)
  add_dependencies(${name} ofnsim-mesh-import)  # as ofn_test
  target_compile_definitions(${name} PRIVATE OFN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ofn_warnings(${name})
endfunction()

# ofn_pytest(NAME FILE [LABELS ...] [TIMEOUT s]): a pytest file of the Python package
# (python/tests), run by ctest with Debian's interpreter (python3 -m pytest) against the build
# tree's package (PYTHONPATH=build/python), in the source folder, with the build folder's TMPDIR
# (tests/test_tmp.h's convention: pytest's tmp_path folders are below it). OFNSIM is the built
# program. Not marked ASAN: an extension module under AddressSanitizer needs the runtime
# preloaded into python (the package is not built in the ASan subset).
function(ofn_pytest name file)
  cmake_parse_arguments(A "" "TIMEOUT" "LABELS" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  set(labels python ${A_LABELS})
  if(NOT A_LABELS)
    list(APPEND labels unit)
  endif()
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/tmp)
  add_test(NAME ${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${PROJECT_BINARY_DIR}/tmp/pytest_${name} ${file}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${A_TIMEOUT}
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TMPDIR=${PROJECT_BINARY_DIR}/tmp;OFNSIM=$<TARGET_FILE:ofnsim>;OFN_BUILD_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND};OFN_PYTHON_INSTALL_DIR=${OFN_PYTHON_INSTALL_DIR};PYTHONDONTWRITEBYTECODE=1")
endfunction()
