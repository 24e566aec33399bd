# test_sim: the kernel, scenarios, run outputs and the CLI (end-to-end runs of the benchmark
# scenes are labelled e2e).
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# Left out of the ASan subset: six more runs of the resolved scenario's round trip (~35 s under
# ASan); CliRun.WritesTheFourFilesAndTheResolvedScenarioRepeatsTheRun makes the same round trip.
ofn_test(test_sim SOURCES ${tests} LIBS ofn::app ASAN
         ASAN_SKIP CliRun.ResolvedScenarioIsCompleteAndRepeatsTheRun)
