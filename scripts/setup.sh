#!/usr/bin/env bash
# Installs everything drumix needs from Debian's packages, then configures and builds it in
# Release under build/. Idempotent: a second run installs nothing new and rebuilds only what
# changed. Usage: scripts/setup.sh [--no-install]   (--no-install: build only)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libhdf5-dev hdf5-tools libsqlite3-dev sqlite3 libssl-dev nlohmann-json3-dev
  libopenmpi-dev openmpi-bin libcli11-dev libnanoflann-dev libvalijson-dev
  libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev libboost-dev
  # fuzzing (scripts/fuzz.sh): clang's libFuzzer
  clang-14 libclang-rt-14-dev
  # pictures; ParaView's pvpython (snapshot test) is python3-paraview, only a Recommends of paraview
  gnuplot-nox paraview python3-paraview
  # a virtual X server: Debian's ParaView renders through X only (scripts/render_snapshot.py)
  xvfb xauth
  # a single-node Slurm for the sbatch template's test (tests/slurm, scripts/slurm/local-cluster.sh)
  slurm-wlm munge python3 time
)

if [[ "${1:-}" != "--no-install" ]]; then
  missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}"
    sudo=""
    [[ $(id -u) -ne 0 ]] && sudo="sudo"
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
  else
    echo "setup: all ${#packages[@]} packages already installed"
  fi
fi

cmake --preset release
cmake --build --preset release
