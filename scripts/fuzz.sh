#!/usr/bin/env bash
# libFuzzer runs of the input parsers (tests/fuzz): fuzz_scenario (scenario loading with
# includes, overrides and every module's Section reads), fuzz_scene (scene parser),
# fuzz_override (`--set` syntax and the to_yaml round trip), fuzz_mesh (assimp mesh loading).
#
#   scripts/fuzz.sh --ci            bounded: 4 targets x 65 s, two at a time (~2.5 min of fuzzing)
#   scripts/fuzz.sh                 the longer run: 30 min per target, two at a time (~1 h)
#   scripts/fuzz.sh --time S [T..]  S seconds per target, only targets T (scenario scene ...)
#
# Builds with clang in build-fuzz (OFN_FUZZ_BUILD overrides): -fsanitize=fuzzer,address,
# undefined on the targets, fuzzer-no-link coverage plus ASan/UBSan on the libraries. Each run
# uses -rss_limit_mb=2048 -timeout=10 -max_len=65536; the committed seeds in
# tests/fuzz/corpus/<target>/ are read, new inputs go to build-fuzz/corpus/<target>/, crashes
# to build-fuzz/artifacts/<target>/. Exits non-zero if any target found a crash, a timeout or an
# out-of-memory input (libFuzzer's own exit status), after printing executions per target.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${OFN_FUZZ_BUILD:-$root/build-fuzz}
per_target=1800
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --ci) per_target=65; shift ;;
    --time) per_target=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ ${#targets[@]} -eq 0 ]] && targets=(scenario scene override mesh)
jobs=${OFN_JOBS:-2}

if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DOFN_FUZZ=ON \
    -DOFN_BUILD_TESTS=OFF -DOFN_BUILD_BENCH=OFF -DOFN_SANITIZE=address,undefined \
    -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link >/dev/null
fi
cmake --build "$build" --target $(printf 'fuzz_%s ' "${targets[@]}") -j "$jobs"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0}
run_one() {
  local t=$1
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t" "$build/logs"
  local dict=()
  [[ -f "$root/tests/fuzz/dict/$t.dict" ]] && dict=(-dict="$root/tests/fuzz/dict/$t.dict")
  "$build/fuzz/fuzz_$t" "$build/corpus/$t" "$root/tests/fuzz/corpus/$t" "${dict[@]}" \
    -max_total_time="$per_target" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t/" >"$build/logs/$t.log" 2>&1
}

declare -A status
pids=()
names=()
i=0
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  names+=("$t")
  i=$((i + 1))
  if ((i % jobs == 0)); then
    for k in "${!pids[@]}"; do
      if wait "${pids[$k]}"; then status[${names[$k]}]=0; else status[${names[$k]}]=$?; fi
    done
    pids=(); names=()
  fi
done
for k in "${!pids[@]}"; do
  if wait "${pids[$k]}"; then status[${names[$k]}]=0; else status[${names[$k]}]=$?; fi
done

fail=0
printf '%-10s %12s %8s %8s  %s\n' target executions seconds corpus result
for t in "${targets[@]}"; do
  log="$build/logs/$t.log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  corpus=$(ls "$build/corpus/$t" | wc -l)
  if [[ ${status[$t]} -eq 0 ]]; then
    result=ok
  else
    result="FAILED (exit ${status[$t]}; see $log and $build/artifacts/$t/)"
    fail=1
  fi
  printf '%-10s %12s %8s %8s  %s\n' "$t" "${execs:-?}" "${secs:-?}" "$corpus" "$result"
done
if [[ $fail -ne 0 ]]; then
  echo "fuzz: crashes found" >&2
  grep -h -A3 "ERROR: \|ofn fuzz:" "$build"/logs/*.log | head -60 >&2 || true
  exit 1
fi
echo "fuzz: no crashes"
