#!/usr/bin/env bash
# Installs what is missing, builds, and passes the whole test suite through ctest: the Release
# suite, then the reliability jobs (AddressSanitizer + UndefinedBehaviorSanitizer over the
# suite, ThreadSanitizer over the concurrent tests, bounded libFuzzer runs).
# Environment: OFN_TEST_QUICK=1 runs only the Release suite; OFN_JOBS sets build parallelism.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${OFN_JOBS:-$(nproc)}
"$root/scripts/setup.sh"

step() { echo; echo "=== $* ($(date +%H:%M:%S))"; }

step "Release build and test suite"
"$root/scripts/build.sh" "$root/build"
(cd "$root/build" && ctest --output-on-failure -j "$jobs" --timeout 900)

if [[ "${OFN_TEST_QUICK:-0}" == "1" ]]; then
  exit 0
fi

step "AddressSanitizer + UndefinedBehaviorSanitizer"
"$root/scripts/build.sh" "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DOFN_SANITIZE=address,undefined -DOFN_BUILD_BENCH=OFF
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  LSAN_OPTIONS=suppressions="$root/tests/lsan.supp":print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j "$jobs" --timeout 1800 -LE "slow|no_asan")

if [[ -x "$root/scripts/tsan.sh" ]]; then
  step "ThreadSanitizer"
  "$root/scripts/tsan.sh"
fi
if [[ -x "$root/scripts/fuzz.sh" ]]; then
  step "Fuzzing (bounded)"
  "$root/scripts/fuzz.sh" --ci
fi
echo
echo "test: all jobs passed"
