#!/usr/bin/env bash
# Runs every study and writes the report OUT_DIR/studies.md with its images (default
# out/studies; docs/studies.md):
# - chapter 3: every scenes/studies/study_*.yaml with ofnstudies;
# - chapter 4 (Fig. 42, 47, 48) and §5.6 (Fig. 63-64): closed-loop `ofnsim run` scenarios
#   (RMAX + adaptive controller + LIDAR + INTOPTOA), each followed by `ofnsim render` (the scene
#   outline and a side still) and scripts/plot_run.py (top/side/history figures).
# Usage: scripts/studies.sh [OUT_DIR]      (BUILD=dir selects the build folder, default build/;
#        it is configured if missing. STUDIES_ONLY=ch3|runs runs one half.)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/studies}
build=${BUILD:-$root/build}
only=${STUDIES_ONLY:-all}
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOFN_WERROR=ON >/dev/null
fi
cmake --build "$build" --target ofnstudies ofnsim -j "${OFN_JOBS:-2}"
mkdir -p "$out"
if [[ $only != runs ]]; then
  for f in "$root"/scenes/studies/study_*.yaml; do
    name=$(basename "$f" .yaml)
    echo "studies: $name"
    "$build/ofnstudies" "$f" --out "$out/$name"
  done
fi
# Closed-loop runs (the list is the report's: scripts/studies_report.py reads run_NAME/).
runs=(climb_limit climb_limit_detect climb_limit_power_steps
  climb_limit_ch3 climb_limit_ch3_detect climb_limit_ch3_power_steps
  latency_level latency_level_0s1 latency_level_0s5 latency_level_1s
  latency_level_blocking_0s1 latency_level_blocking_0s5 latency_level_blocking_1s)
if [[ $only != ch3 ]]; then
  for name in "${runs[@]}"; do
    echo "studies: ofnsim run scenes/studies/$name.yaml"
    "$build/ofnsim" run "$root/scenes/studies/$name.yaml" --out "$out/run_$name" --quiet \
      --set run.record_wall_time=false
    "$build/ofnsim" render "$out/run_$name" --view side --size 960x540 >/dev/null ||
      echo "studies: render of $name failed (figures without obstacles)" >&2
    /usr/bin/python3 "$root/scripts/plot_run.py" "$out/run_$name" --title "$name" >/dev/null
  done
fi
/usr/bin/python3 "$root/scripts/studies_report.py" "$out"
echo "studies: report in $out/studies.md"
