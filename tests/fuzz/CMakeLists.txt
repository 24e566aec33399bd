# libFuzzer targets (OFN_FUZZ=ON, clang only): the scenario loader (includes, overrides, the
# Section reads of every module), the scene parser, the `--set` override syntax and mesh
# loading. Each target's seed corpus is tests/fuzz/corpus/<target>/; scripts/fuzz.sh runs them.
# The libraries must be built with -fsanitize=fuzzer-no-link (coverage) and address,undefined:
# scripts/fuzz.sh configures the build folder that way.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "OFN_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(ofn_fuzz_targets scenario scene override mesh)
set(ofn_fuzz_libs_scenario ofn::sim)
set(ofn_fuzz_libs_scene ofn::scenes)
set(ofn_fuzz_libs_override ofn::core)
set(ofn_fuzz_libs_mesh ofn::scenes)
foreach(t ${ofn_fuzz_targets})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE ${ofn_fuzz_libs_${t}})
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE OFN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  ofn_warnings(fuzz_${t})
endforeach()
add_custom_target(ofn_fuzzers DEPENDS fuzz_scenario fuzz_scene fuzz_override fuzz_mesh)
