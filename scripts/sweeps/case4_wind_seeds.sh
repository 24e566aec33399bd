#!/usr/bin/env bash
# Turbulence intensity on benchmark case 4 (the cube) with several seeds: Dryden turbulence
# (MIL-F-8785C: light 15 kn, moderate 30 kn, severe 45 kn at 20 ft) for 5 seeds each, in
# OUT/wind_<w>kn_seed_<s>/. The seed changes every random process of a run (run.seed).
# Needs vehicle.model=rmax with its wind section (vehicle.wind.turbulence.*): accepted now.
# PLUGIN (default builtin:waypoints, which does not avoid: it flies into the cube) picks the
# guidance, e.g. PLUGIN=builtin:intoptoa.
# Usage: scripts/sweeps/case4_wind_seeds.sh [OUT_DIR]
set -euo pipefail
source "$(dirname "$0")/common.sh"
out=${1:-sweep-case4-wind}
base=$root/scenes/benchmark/case4.yaml
plugin=${PLUGIN:-builtin:waypoints}
require_keys "$base" "guidance.plugin=$plugin" vehicle.model=rmax vehicle.wind.turbulence.enabled=true \
  "vehicle.wind.turbulence.wind_speed_20ft=15 kn"
mkdir -p "$out"
for w in 0 15 30 45; do
  for s in 1 2 3 4 5; do
    "$ofnsim" run "$base" --set "guidance.plugin=$plugin" --set vehicle.model=rmax --set vehicle.wind.turbulence.enabled=true \
      --set "vehicle.wind.turbulence.wind_speed_20ft=$w kn" --seed "$s" \
      --out "$out/wind_${w}kn_seed_$s" --quiet || echo "wind $w kn seed $s: run failed" >&2
  done
done
"$root/scripts/sweeps/summarize.py" "$out"/wind_*/ > "$out/table.csv"
echo "wrote $out/table.csv"
