#!/usr/bin/env bash
# Installs the Debian 12 packages aggfit needs, only those that are missing (idempotent).
# Runs as root (or through sudo when available).
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libnlopt-dev libnlopt-cxx-dev libceres-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libboost-dev
  pybind11-dev python3-dev python3-numpy python3-h5py python3-meshio
  libopenmpi-dev openmpi-bin
  gnuplot-nox
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

as_root=()
[ "$(id -u)" -ne 0 ] && as_root=(sudo)
echo "install-deps: installing ${missing[*]}"
"${as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends \
  "${missing[@]}" >/dev/null
echo "install-deps: done"
