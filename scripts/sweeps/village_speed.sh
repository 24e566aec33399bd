#!/usr/bin/env bash
# Command speed on the village course (thesis §6.5 flew the closed course at 15 and 25 ft/s).
# One `ofnsim run` per speed, in OUT/speed_<v>ftps/; then OUT/table.csv (one row per run).
# Works now with the waypoint follower (keys guidance.cruise_speed, run.seed).
# Usage: scripts/sweeps/village_speed.sh [OUT_DIR]     (OFNSIM=... picks the binary)
set -euo pipefail
source "$(dirname "$0")/common.sh"
out=${1:-sweep-village-speed}
base=$root/scenes/village.yaml
speeds=(10 15 20 25)
require_keys "$base" "guidance.cruise_speed=15 ft/s"
mkdir -p "$out"
for v in "${speeds[@]}"; do
  # A failed run (exit 2: bad value; 1: internal) is reported and the loop goes on.
  "$ofnsim" run "$base" --set "guidance.cruise_speed=$v ft/s" --set run.seed=1 \
    --out "$out/speed_${v}ftps" --quiet || echo "speed $v ft/s: run failed" >&2
done
"$root/scripts/sweeps/summarize.py" "$out"/speed_*/ > "$out/table.csv"
echo "wrote $out/table.csv"
