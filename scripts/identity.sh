#!/usr/bin/env bash
# Writes the deterministic outputs a refactoring must keep byte-identical (issue 18): the six
# benchmark runs (full stack, `ofnsim bench --no-images`), the chapter-3 studies (ofnstudies on
# scenes/studies/study_*.yaml) and the closed-loop study runs of scripts/studies.sh, all with
# run.record_wall_time=false. Compare two trees with `diff -r BEFORE AFTER`.
#   scripts/identity.sh OUT_DIR [BUILD_DIR]
# bench.json/bench.md hold wall times and are left out; every case folder is compared whole.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: scripts/identity.sh OUT_DIR [BUILD_DIR]}
build=${2:-$root/build}
[[ -e "$out" ]] && { echo "identity: $out exists; give a new folder" >&2; exit 2; }
mkdir -p "$out"
"$build/ofnsim" bench --no-images --jobs 2 --set run.record_wall_time=false --out "$out/bench.tmp" >/dev/null
for c in 1 2 3 4 5 6; do mv "$out/bench.tmp/case$c" "$out/bench_case$c"; done
rm -r "$out/bench.tmp"
for f in "$root"/scenes/studies/study_*.yaml; do
  "$build/ofnstudies" "$f" --no-timing --out "$out/$(basename "$f" .yaml)" >/dev/null
done
for name in climb_limit climb_limit_detect climb_limit_power_steps latency_level \
    latency_level_0s5 latency_level_blocking_0s5 controller_fig45_climb controller_robust_base; do
  "$build/ofnsim" run "$root/scenes/studies/$name.yaml" --out "$out/run_$name" --quiet \
    --set run.record_wall_time=false
done
echo "identity: outputs in $out ($(find "$out" -type f | wc -l) files)"
