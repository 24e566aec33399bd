#!/usr/bin/env bash
# ThreadSanitizer job: builds the test executables that carry the ctest label `tsan` (found in
# tests/*/CMakeLists.txt: ofn_test(NAME ... LABELS ... tsan ...)) with -fsanitize=thread in
# build-tsan (OFN_TSAN_BUILD overrides), and runs `ctest -L tsan` with halt_on_error=1: any
# report fails the job. Today: test_reliability_tsan (`ofnsim bench --jobs 2`) and
# test_sqp_parallel (two SQP solves and two threaded SQP planners at once: the SQP backend has no
# lock); the asynchronous optimiser and the sweep runner add their own tsan-labelled tests.
#   scripts/tsan.sh          build and run
# Environment: OFN_JOBS sets build parallelism (default 2).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${OFN_TSAN_BUILD:-$root/build-tsan}
jobs=${OFN_JOBS:-2}

# Test executables labelled tsan: scan each tests/<module>/CMakeLists.txt for ofn_test() calls.
mapfile -t targets < <(python3 - "$root" <<'PY'
import pathlib, re, sys
root = pathlib.Path(sys.argv[1])
call = re.compile(r'ofn_test\(\s*(\w+)((?:[^()]|\([^()]*\))*)\)', re.S)
for f in sorted((root / "tests").glob("*/CMakeLists.txt")):
    text = re.sub(r'#[^\n]*', '', f.read_text())
    for name, body in call.findall(text):
        m = re.search(r'\bLABELS\b(.*?)(?:\b(?:SOURCES|LIBS|TIMEOUT)\b|$)', body, re.S)
        if m and re.search(r'\btsan\b', m.group(1)):
            print(name)
PY
)
if [[ ${#targets[@]} -eq 0 ]]; then
  echo "tsan: no test is labelled tsan"
  exit 0
fi
echo "tsan: building ${targets[*]}"
if [[ ! -f "$build/build.ninja" ]]; then
  # -O1 -g1: a third of the compile time of -O2 -g, with line numbers in every report.
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DOFN_SANITIZE=thread -DOFN_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" --target "${targets[@]}" -j "$jobs"
# ctest would report the unbuilt executables of other modules as failures: run only the label.
cd "$build"
# A new folder gets the measured test durations (tests/ctest_costs/): the longest start first.
if [[ ! -f Testing/Temporary/CTestCostData.txt && -f "$root/tests/ctest_costs/tsan.txt" ]]; then
  mkdir -p Testing/Temporary
  cp "$root/tests/ctest_costs/tsan.txt" Testing/Temporary/CTestCostData.txt
fi
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}" \
  ctest --output-on-failure -L tsan --timeout 900 -j "$jobs"
