#!/usr/bin/env bash
# libFuzzer runs of the input parsers (tests/fuzz): fuzz_scenario (scenario loading with
# includes, overrides and every module's Section reads), fuzz_scene (scene parser),
# fuzz_override (`--set` syntax and the to_yaml round trip), fuzz_mesh (assimp mesh loading),
# fuzz_sweep_spec (sweep spec expansion, plan.json round trip), fuzz_plugin_json (a guidance
# plug-in's summary, event, log-column and error texts through a short run).
#
#   scripts/fuzz.sh --ci            bounded: 6 targets x 65 s, two at a time (~3.5 min of fuzzing)
#   scripts/fuzz.sh                 the longer run: 30 min per target, two at a time (~1.5 h)
#   scripts/fuzz.sh --time S [T..]  S seconds per target, only targets T (scenario scene ...)
#   scripts/fuzz.sh --long [T..]    the campaign: each target to 10^6 executions (-runs=1000000,
#                                   no time limit; mesh in-process: fuzz_mesh_inproc)
#
# Builds with clang in build-fuzz (OFN_FUZZ_BUILD overrides): -fsanitize=fuzzer,address,
# undefined on the targets, fuzzer-no-link coverage plus ASan/UBSan on the libraries
# (OFN_FUZZ_SANITIZE=undefined: a faster build without ASan, default folder build-fuzz-ubsan;
# replay its corpus under ASan afterwards). Each run uses -rss_limit_mb=2048 -timeout=10
# -max_len=65536; the committed seeds in tests/fuzz/corpus/<target>/ are read, new inputs go to
# build-fuzz/corpus/<target>/, crashes to build-fuzz/artifacts/<target>/. Exits non-zero if any
# target found a crash, a timeout or an out-of-memory input (libFuzzer's own exit status), after
# printing per target: executions, seconds, final coverage (cov: edges, ft: features), corpus.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sanitize=${OFN_FUZZ_SANITIZE:-address,undefined}
default_build=$root/build-fuzz
[[ $sanitize != address,undefined ]] && default_build=$root/build-fuzz-${sanitize//,/-}
build=${OFN_FUZZ_BUILD:-$default_build}
per_target=1800
long=0
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --ci) per_target=65; shift ;;
    --time) per_target=$2; shift 2 ;;
    --long) long=1; shift ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ ${#targets[@]} -eq 0 ]] && targets=(scenario scene override mesh sweep_spec plugin_json)
jobs=${OFN_JOBS:-2}

# The executable of a target: in the campaign, mesh imports in-process (no fork per input).
exe_of() {
  if [[ $long -eq 1 && $1 == mesh ]]; then echo fuzz_mesh_inproc; else echo "fuzz_$1"; fi
}

if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DOFN_FUZZ=ON \
    -DOFN_BUILD_TESTS=OFF -DOFN_BUILD_BENCH=OFF -DOFN_SANITIZE="$sanitize" \
    -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link >/dev/null
fi
exes=()
for t in "${targets[@]}"; do exes+=("$(exe_of "$t")"); done
# fuzz_mesh imports through the helper program (scenes/mesh_import/main.cpp), found in the
# build folder.
[[ " ${targets[*]} " == *" mesh "* ]] && exes+=(ofnsim-mesh-import)
cmake --build "$build" --target "${exes[@]}" -j "$jobs"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0}
run_one() {
  local t=$1
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t" "$build/logs"
  local dict=()
  [[ -f "$root/tests/fuzz/dict/$t.dict" ]] && dict=(-dict="$root/tests/fuzz/dict/$t.dict")
  local bound=(-max_total_time="$per_target")
  # In-process assimp may crash where the isolated import reports an error: the campaign's mesh
  # run goes on after a crash (fork mode); its inputs are then replayed through fuzz_mesh.
  [[ $long -eq 1 ]] && bound=(-runs=1000000)
  [[ $long -eq 1 && $t == mesh ]] && bound=(-runs=1000000 -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  "$build/fuzz/$(exe_of "$t")" "$build/corpus/$t" "$root/tests/fuzz/corpus/$t" "${dict[@]}" \
    "${bound[@]}" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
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
printf '%-12s %12s %8s %7s %7s %8s  %s\n' target executions seconds cov ft corpus result
for t in "${targets[@]}"; do
  log="$build/logs/$t.log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  # The last status line (#N ... cov: C ft: F ...), libFuzzer's or fork mode's.
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  if [[ -z $execs ]]; then execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#' || true); fi
  corpus=$(ls "$build/corpus/$t" | wc -l)
  if [[ ${status[$t]} -eq 0 ]]; then
    result=ok
  else
    result="FAILED (exit ${status[$t]}; see $log and $build/artifacts/$t/)"
    fail=1
  fi
  printf '%-12s %12s %8s %7s %7s %8s  %s\n' "$t" "${execs:-?}" "${secs:-?}" "${cov:-?}" "${ft:-?}" \
    "$corpus" "$result"
done
if [[ $fail -ne 0 ]]; then
  echo "fuzz: crashes found" >&2
  grep -h -A3 "ERROR: \|ofn fuzz:" "$build"/logs/*.log | head -60 >&2 || true
  exit 1
fi
echo "fuzz: no crashes"
