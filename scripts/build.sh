#!/usr/bin/env bash
# Configures and builds ofnsim (Release, warnings as errors) into BUILD_DIR (default build/).
# Usage: scripts/build.sh [BUILD_DIR] [extra cmake -D options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
shift || true
jobs=${OFN_JOBS:-$(nproc)}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOFN_WERROR=ON "$@" >/dev/null
cmake --build "$build" -j "$jobs"
