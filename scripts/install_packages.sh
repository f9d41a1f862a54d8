#!/usr/bin/env bash
# Installs the Debian packages beltlab needs, only those that are missing (idempotent).
# Usage: scripts/install_packages.sh [--bench]   (--bench adds the reference solvers for bench/)
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libceres-dev libnlopt-cxx-dev libsuitesparse-dev
  libopenblas-serial-dev libhdf5-dev libcli11-dev catch2 libtomlplusplus-dev libopenmpi-dev
  openmpi-bin python3-matplotlib python3-h5py python3-numpy)
if [[ "${1:-}" == "--bench" ]]; then
  packages+=(liggghts calculix-ccx)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install_packages: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_packages: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
