# test_sweep: sweep specs (grid, zip, ranges, samples, errors), local sweeps through child
# `ofnsim run` processes (resume after kill -9, failed runs, collect), and the Slurm path against
# a real single-node Slurm that the test starts itself (SweepSlurm.*: labelled `slurm`, skipped
# with a message where the daemons cannot start). No test uses threads (no `tsan` label).
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
ofn_test(test_sweep SOURCES ${tests} LIBS ofn::app)
# The tests run this build's ofnsim as the child of every sweep.
add_dependencies(test_sweep ofnsim)
# ofn_test labels the whole executable; a ctest include file, read after the discovered tests,
# relabels the Slurm tests `slurm` (ctest -L slurm runs them, -LE slurm leaves them out).
set(label_file ${CMAKE_CURRENT_BINARY_DIR}/test_sweep_labels.cmake)
file(WRITE ${label_file}
     "set_tests_properties(SweepSlurm.ArrayJobRunsEveryRunResumesAndCollects\n"
     "                     PROPERTIES LABELS slurm TIMEOUT 300)\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})

file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(benches)
  ofn_bench(bench_sweep SOURCES ${benches} LIBS ofn::app)
  if(TARGET bench_sweep)
    add_dependencies(bench_sweep ofnsim)
    target_compile_definitions(bench_sweep PRIVATE OFN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  endif()
endif()
