#!/usr/bin/env bash
# Available engine power on the climb-limit study (thesis §4.2, Fig. 42: 6,300 of 11,500
# lbf ft/s; docs/vehicle.md: this RMAX model needs 0.828 of rated power for the thesis's 18 ft/s
# climb limit). One RMAX run per power fraction, in OUT/power_<f>/, on
# scenes/studies/climb_limit.yaml (detector off; BASE=... picks another scenario, e.g.
# scenes/studies/climb_limit_detect.yaml). FRACTIONS="0.8 0.9" overrides the list. ~30 s each.
# Usage: scripts/sweeps/climb_power.sh [OUT_DIR]
set -euo pipefail
source "$(dirname "$0")/common.sh"
out=${1:-sweep-climb-power}
base=${BASE:-$root/scenes/studies/climb_limit.yaml}
if [[ ! -f "$base" ]]; then
  echo "this sweep cannot run yet: the climb-limit study scene $base does not exist (set BASE)" >&2
  exit 2
fi
require_keys "$base" vehicle.model=rmax "vehicle.engine.available_power_fraction=0.9"
mkdir -p "$out"
for f in ${FRACTIONS:-0.70 0.75 0.80 0.828 0.90 1.00}; do
  "$ofnsim" run "$base" --set vehicle.model=rmax \
    --set "vehicle.engine.available_power_fraction=$f" --out "$out/power_$f" --quiet ||
    echo "power fraction $f: run failed" >&2
done
"$root/scripts/sweeps/summarize.py" "$out"/power_*/ > "$out/table.csv"
echo "wrote $out/table.csv"
