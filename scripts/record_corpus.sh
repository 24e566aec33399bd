#!/usr/bin/env bash
# Records the horizon-problem corpus for bench_solvers and the corpus test
# (guidance.intoptoa.record_problems, docs/intoptoa.md "Problem corpus"): every solve of
#   - the six benchmark cases (scenes/benchmark/run_case1..6.yaml) flown with Ipopt and the
#     straight guess (the defaults), and again with the SQP and the shifted guess (other
#     trajectories, and problems that carry the SQP's warm-start multipliers);
#   - scenes the benchmark has not seen: the village course (15 ft/s, LIDAR faults off) and the
#     chapter-4 climb-limit study (Fig. 47), both with the defaults.
# Each run's problems are named after its run folder (case3_ipopt_s00012.json, ...). About 1,900
# files, ~250 MB: not committed (tests/intoptoa/corpus/ holds a small committed subset).
#   scripts/record_corpus.sh [OUT_DIR]     default out/corpus; env OFNSIM (default build/ofnsim),
#                                          JOBS (default 2) runs in parallel
# OUT_DIR/problems/ gets the problems, OUT_DIR/runs/ the run folders. Existing problem files are
# never overwritten (a re-run into the same folder skips them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/corpus}
ofnsim=${OFNSIM:-$root/build/ofnsim}
jobs=${JOBS:-2}
mkdir -p "$out/problems" "$out/runs"
cmds=()
for c in 1 2 3 4 5 6; do
  cmds+=("$root/scenes/benchmark/run_case$c.yaml case${c}_ipopt")
  cmds+=("$root/scenes/benchmark/run_case$c.yaml case${c}_sqp_shifted --set guidance.intoptoa.solver.backend=sqp --set guidance.intoptoa.initial_guess=shifted")
done
cmds+=("$root/scenes/village_course.yaml village15_ipopt --set run.duration=240s")
cmds+=("$root/scenes/studies/climb_limit_detect.yaml fig47_ipopt")
printf '%s\n' "${cmds[@]}" | xargs -P "$jobs" -L 1 bash -c '
  scene=$0; name=$1; shift
  "'"$ofnsim"'" run "$scene" --out "'"$out"'/runs/$name" \
    --set guidance.intoptoa.record_problems="'"$out"'/problems" "$@" >/dev/null \
    || echo "run $name failed (status above)" >&2
  echo "$name: $(ls "'"$out"'/problems" | grep -c "^${name}_") problems"'
echo "corpus: $(ls "$out/problems" | wc -l) problems in $out/problems ($(du -sh "$out/problems" | cut -f1))"
