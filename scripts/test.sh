#!/usr/bin/env bash
# Installs what is missing, builds, and passes the whole test suite through ctest. Three jobs,
# each test in at least one of them, every test of the suite under a sanitizer:
#   1. the whole suite in a Release build (-O3) instrumented with UndefinedBehaviorSanitizer
#      (build-test/; no recovery: any report fails its test), the fuzz corpora replayed included;
#   2. AddressSanitizer (+ LeakSanitizer) over the test executables marked ASAN in their
#      CMakeLists (the parsers, files, child processes, the kernel, the solvers, the plug-in
#      ABI, rendering) and the fuzz corpora (build-asan/, OFN_ASAN_SUBSET=ON, -O1 -g1);
#   3. ThreadSanitizer over the tests labelled tsan (scripts/tsan.sh).
# The libFuzzer campaigns are not part of it (scripts/fuzz.sh runs them; CI replays their
# committed corpora in jobs 1 and 2). Nor are the Google Benchmark programs, which no test runs:
# the main job's Release build (scripts/build.sh, warnings as errors) compiles them, and a
# sanitized copy of them cost its first job 56 s of compile CPU and 26 s of build time
# (the clean-clone builds' .ninja_log, 2026-12-24).
# Environment: OFN_TEST_QUICK=1 runs only job 1; OFN_JOBS sets build parallelism.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${OFN_JOBS:-$(nproc)}
"$root/scripts/setup.sh"

step() { echo; echo "=== $* ($(date +%H:%M:%S))"; }
# A new build folder gets the measured test durations of its job (tests/ctest_costs/), so that
# `ctest -j` starts the longest tests first rather than last; ctest keeps its own afterwards.
seed_costs() {
  local dst="$1/Testing/Temporary/CTestCostData.txt"
  if [[ ! -f "$dst" && -f "$root/tests/ctest_costs/$2.txt" ]]; then
    mkdir -p "$(dirname "$dst")"
    cp "$root/tests/ctest_costs/$2.txt" "$dst"
  fi
}

step "Release build with UndefinedBehaviorSanitizer, the whole suite"
"$root/scripts/build.sh" "$root/build-test" -DOFN_SANITIZE=undefined -DOFN_BUILD_BENCH=OFF
seed_costs "$root/build-test" ubsan
(cd "$root/build-test" && UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j "$jobs" --timeout 900)

if [[ "${OFN_TEST_QUICK:-0}" == "1" ]]; then
  exit 0
fi

step "AddressSanitizer: the ASAN-marked tests and the fuzz corpora"
"$root/scripts/build.sh" "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DOFN_SANITIZE=address -DOFN_ASAN_SUBSET=ON -DOFN_BUILD_BENCH=OFF
seed_costs "$root/build-asan" asan
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  LSAN_OPTIONS=suppressions="$root/tests/lsan.supp":print_suppressions=0 \
  ctest --output-on-failure -j "$jobs" --timeout 1800 -LE "slow|no_asan")

if [[ -x "$root/scripts/tsan.sh" ]]; then
  step "ThreadSanitizer"
  "$root/scripts/tsan.sh"
fi
echo
echo "test: all jobs passed ($(date +%H:%M:%S))"
