#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the benchmark cases 1-6 headless,
# writing the report (bench.md, bench.json), each case's run outputs and images into OUT_DIR
# (default out/bench).
# Usage: scripts/main.sh [OUT_DIR] [ofnsim bench options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/bench}
shift || true
"$root/scripts/setup.sh"
"$root/scripts/build.sh" "$root/build"
"$root/build/ofnsim" bench --out "$out" "$@"
echo "main: report in $out/bench.md"
