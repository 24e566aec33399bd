# The fuzz targets of the input parsers: the scenario loader (includes, overrides, the Section
# reads of every module), the scene parser, the `--set` override syntax and mesh loading. Each
# target's corpus is tests/fuzz/corpus/<target>/ (seeds, minimised finds and the inputs of every
# bug fuzzing found).
#
# In every test build (OFN_BUILD_TESTS), each target is also linked with a replay driver
# (replay_main.cpp) into fuzz_replay_<target>, and ctest replays its committed corpus
# (FuzzReplay.<target>, labels fuzz_replay and asan): the corpora run in the Release build and
# under the sanitizers without libFuzzer. With OFN_FUZZ (clang only) the libFuzzer executables
# fuzz_<target> are built as well, for scripts/fuzz.sh; the libraries must then be built with
# -fsanitize=fuzzer-no-link (coverage), which scripts/fuzz.sh configures.
set(ofn_fuzz_targets scenario scene override mesh)
set(ofn_fuzz_libs_scenario ofn::sim)
set(ofn_fuzz_libs_scene ofn::scenes)
set(ofn_fuzz_libs_override ofn::core)
set(ofn_fuzz_libs_mesh ofn::scenes)
ofn_library(fuzzsupport INTERFACE HEADERS fuzz_util.h DEPS ofn::core)

if(OFN_BUILD_TESTS)
  foreach(t ${ofn_fuzz_targets})
    add_executable(fuzz_replay_${t} fuzz_${t}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${t} PRIVATE ${ofn_fuzz_libs_${t}} ofn::fuzzsupport)
    target_compile_definitions(fuzz_replay_${t} PRIVATE OFN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    ofn_warnings(fuzz_replay_${t})
    add_test(NAME FuzzReplay.${t}
             COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(FuzzReplay.${t} PROPERTIES LABELS "fuzz_replay;asan" TIMEOUT 600
                         ENVIRONMENT "TMPDIR=${PROJECT_BINARY_DIR}/tmp")
  endforeach()
endif()

if(OFN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OFN_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  foreach(t ${ofn_fuzz_targets})
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE ${ofn_fuzz_libs_${t}} ofn::fuzzsupport)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${t} PRIVATE OFN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    ofn_warnings(fuzz_${t})
  endforeach()
  add_custom_target(ofn_fuzzers DEPENDS fuzz_scenario fuzz_scene fuzz_override fuzz_mesh)
endif()
