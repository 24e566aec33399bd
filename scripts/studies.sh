#!/usr/bin/env bash
# Runs every chapter-3 study scenario (scenes/studies/study_*.yaml) with ofnstudies and writes
# the report OUT_DIR/studies.md with its images (default out/studies). docs/studies.md.
# Usage: scripts/studies.sh [OUT_DIR]      (BUILD=dir selects the build folder, default build/)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/studies}
build=${BUILD:-$root/build}
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOFN_WERROR=ON >/dev/null
fi
cmake --build "$build" --target ofnstudies -j "${OFN_JOBS:-2}"
mkdir -p "$out"
for f in "$root"/scenes/studies/study_*.yaml; do
  name=$(basename "$f" .yaml)
  echo "studies: $name"
  "$build/ofnstudies" "$f" --out "$out/$name"
done
/usr/bin/python3 "$root/scripts/studies_report.py" "$out"
echo "studies: report in $out/studies.md"
