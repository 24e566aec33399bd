# test_reliability: process-level faults of the ofnsim binary (SIGINT, SIGTERM, kill -9,
# unwritable and full output folders), determinism across runs and bench workers, and the
# documented limits (docs/limits.md). The tests that spawn ofnsim need the binary built.
# test_reliability_tsan: the tests that exercise threads, labelled tsan (scripts/tsan.sh runs
# `ctest -L tsan` in a ThreadSanitizer build); a second executable because ctest labels are
# per executable and the process tests need not run under TSan.
ofn_test(test_reliability SOURCES test_process_faults.cpp test_determinism.cpp test_limits.cpp
                                 test_fuzz_regressions.cpp test_hostile_inputs.cpp
         LIBS ofn::app LABELS reliability ASAN)
add_dependencies(test_reliability ofnsim)
# test_numerical_guards: a NaN injected per module stops the run naming module and tick.
# test_faults_in_flight: INTOPTOA flights with sensor, engine and solver faults (slow: tens of
# seconds per flight, so not in the sanitizer job). One label only: ofn_test's gtest discovery
# does not take a list of labels.
ofn_test(test_numerical_guards SOURCES test_numerical_guards.cpp LIBS ofn::app LABELS reliability
         ASAN)
ofn_test(test_faults_in_flight SOURCES test_faults_in_flight.cpp LIBS ofn::app LABELS slow)
ofn_test(test_reliability_tsan SOURCES test_threads.cpp LIBS ofn::app LABELS tsan)
