#!/usr/bin/env bash
# LIDAR range on benchmark case 3 (the wall; thesis §6.1-6.3 used a 200 ft sensor): INTOPTOA
# flown with ranges from 100 to 300 ft, two runs at a time (xargs -P 2), in OUT/range_<r>ft/.
# Needs sensors.lidar.max_range (the LIDAR in the scenario) and guidance.plugin=builtin:intoptoa:
# both are accepted since the kernel wiring of commit e845adc (the script checks them first and
# stops with ofnsim's message otherwise). INTOPTOA runs take many seconds each. RANGE_KEY=...
# VALUE_UNIT=... vary another key with the same loop.
# Usage: scripts/sweeps/case3_sensor_range.sh [OUT_DIR]
set -euo pipefail
source "$(dirname "$0")/common.sh"
out=${1:-sweep-case3-range}
base=$root/scenes/benchmark/case3.yaml
key=${RANGE_KEY:-sensors.lidar.max_range}
unit=${VALUE_UNIT:-ft}
plugin=${PLUGIN:-builtin:intoptoa}
require_keys "$base" "guidance.plugin=$plugin" "$key=200 $unit"
mkdir -p "$out"
printf '%s\n' 100 150 200 250 300 |
  xargs -P 2 -I{} "$ofnsim" run "$base" --set "guidance.plugin=$plugin" --set "$key={} $unit" \
    --out "$out/range_{}$unit" --quiet
"$root/scripts/sweeps/summarize.py" "$out"/range_*/ > "$out/table.csv"
echo "wrote $out/table.csv"
