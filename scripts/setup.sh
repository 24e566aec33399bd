#!/usr/bin/env bash
# Installs what ofnsim needs from Debian 12's packages, only what is missing (idempotent; a few
# seconds when everything is there). Nothing is downloaded from anywhere else.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config make git
  # libraries (README.md, "Dependencies")
  libeigen3-dev libsundials-dev libbullet-dev coinor-libipopt-dev libosmesa6-dev libassimp-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libpng-dev libssl-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # sanitizer and fuzzing jobs (clang's libFuzzer and sanitizer runtimes)
  clang libclang-rt-14-dev
  # figures and replay videos
  python3 python3-matplotlib python3-numpy ffmpeg
  # the Python package (python/, docs/python.md) and its tests
  python3-dev pybind11-dev python3-pytest
  # cluster sweeps: a real single-node Slurm for the sweep tests
  slurm-wlm munge
)
# More packages can be added with OFN_SETUP_EXTRA="pkg1 pkg2".
if [[ -n "${OFN_SETUP_EXTRA:-}" ]]; then
  read -r -a extra <<<"${OFN_SETUP_EXTRA}"
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null; then sudo_cmd=(sudo); else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
  "${missing[@]}"
