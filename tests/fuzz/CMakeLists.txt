# The fuzz targets of the input parsers: the scenario loader (includes, overrides, the Section
# reads of every module), the scene parser, the `--set` override syntax, mesh loading, the sweep
# spec expander (plan.json round trip) and the JSON a guidance plug-in hands the host (summary,
# events, log columns, last error through a short run). Each target's corpus is tests/fuzz/corpus/<target>/ (seeds, minimised finds and the inputs of every
# bug fuzzing found).
#
# In every test build (OFN_BUILD_TESTS), each target is also linked with a replay driver
# (replay_main.cpp) into fuzz_replay_<target>, and ctest replays its committed corpus
# (FuzzReplay.<target>, labels fuzz_replay and asan): the corpora run in the Release build and
# under the sanitizers without libFuzzer. With OFN_FUZZ (clang only) the libFuzzer executables
# fuzz_<target> are built as well, for scripts/fuzz.sh; the libraries must then be built with
# -fsanitize=fuzzer-no-link (coverage), which scripts/fuzz.sh configures. The YAML targets'
# libFuzzer executables get the structure-aware mutator (yaml_mutator.cpp); fuzz_mesh_inproc
# is fuzz_mesh importing in-process (mesh_in_process.cpp), for the long campaign; the libFuzzer
# executable of plugin_json links no_fsync.cpp (fsync returns at once; the replay keeps it).
set(ofn_fuzz_targets scenario scene override mesh sweep_spec plugin_json)
set(ofn_fuzz_libs_scenario ofn::sim)
set(ofn_fuzz_libs_scene ofn::scenes)
set(ofn_fuzz_libs_override ofn::core)
set(ofn_fuzz_libs_mesh ofn::scenes)
# The sweep spec code is compiled into its target (ofn::app would pull in every module).
set(ofn_fuzz_libs_sweep_spec ofn::core)
set(ofn_fuzz_srcs_sweep_spec ${PROJECT_SOURCE_DIR}/sim/app/sweep_spec.cpp)
set(ofn_fuzz_incs_sweep_spec ${PROJECT_SOURCE_DIR})
set(ofn_fuzz_libs_plugin_json ofn::sim)
set(ofn_fuzz_yaml_targets scenario scene sweep_spec)
ofn_library(fuzzsupport INTERFACE HEADERS fuzz_util.h DEPS ofn::core)

if(OFN_BUILD_TESTS)
  foreach(t ${ofn_fuzz_targets})
    add_executable(fuzz_replay_${t} fuzz_${t}.cpp ${ofn_fuzz_srcs_${t}} replay_main.cpp)
    target_link_libraries(fuzz_replay_${t} PRIVATE ${ofn_fuzz_libs_${t}} ofn::fuzzsupport)
    target_include_directories(fuzz_replay_${t} PRIVATE ${ofn_fuzz_incs_${t}})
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
  set(ofn_fuzz_srcs_mesh_inproc ${CMAKE_CURRENT_SOURCE_DIR}/mesh_in_process.cpp)
  # The libFuzzer executable of plugin_json skips fsync (no_fsync.cpp; its replay does not).
  list(APPEND ofn_fuzz_srcs_plugin_json ${CMAKE_CURRENT_SOURCE_DIR}/no_fsync.cpp)
  set(ofn_fuzz_libs_mesh_inproc ${ofn_fuzz_libs_mesh})
  foreach(t ${ofn_fuzz_yaml_targets})
    set(ofn_fuzz_srcs_${t} ${ofn_fuzz_srcs_${t}} ${CMAKE_CURRENT_SOURCE_DIR}/yaml_mutator.cpp)
    set(ofn_fuzz_libs_${t} ${ofn_fuzz_libs_${t}} yaml-cpp)
  endforeach()
  foreach(t ${ofn_fuzz_targets} mesh_inproc)
    set(main fuzz_${t}.cpp)
    if(t STREQUAL "mesh_inproc")
      set(main fuzz_mesh.cpp)
    endif()
    add_executable(fuzz_${t} ${main} ${ofn_fuzz_srcs_${t}})
    target_link_libraries(fuzz_${t} PRIVATE ${ofn_fuzz_libs_${t}} ofn::fuzzsupport)
    target_include_directories(fuzz_${t} PRIVATE ${ofn_fuzz_incs_${t}})
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${t} PRIVATE OFN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    ofn_warnings(fuzz_${t})
  endforeach()
  set(ofn_fuzzers_list)
  foreach(t ${ofn_fuzz_targets} mesh_inproc)
    list(APPEND ofn_fuzzers_list fuzz_${t})
  endforeach()
  add_custom_target(ofn_fuzzers DEPENDS ${ofn_fuzzers_list})
endif()
