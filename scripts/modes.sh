#!/usr/bin/env bash
# Flies the chapter-3 flight-mode scenarios (scenes/modes/to_fig*.yaml: time-optimal avoidance,
# thesis Fig. 20-27; tf_fig*.yaml: terrain following, Fig. 31-34 and 39-40) with `ofnsim run`
# and writes OUT_DIR/modes.md (default out/modes; docs/intoptoa.md "Chapter-3 flight modes").
# Usage: scripts/modes.sh [OUT_DIR]   (BUILD=dir selects the build folder, default build/)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/modes}
build=${BUILD:-$root/build}
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOFN_WERROR=ON >/dev/null
fi
cmake --build "$build" --target ofnsim -j "${OFN_JOBS:-2}"
mkdir -p "$out"
for f in "$root"/scenes/modes/to_fig*.yaml "$root"/scenes/modes/tf_fig*.yaml; do
  name=$(basename "$f" .yaml)
  echo "modes: ofnsim run scenes/modes/$name.yaml"
  "$build/ofnsim" run "$f" --out "$out/$name" --quiet --set run.record_wall_time=false
done
/usr/bin/python3 "$root/scripts/modes_report.py" "$out"
echo "modes: report in $out/modes.md"
