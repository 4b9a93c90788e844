#!/usr/bin/env bash
# Install every Debian package the toolkit needs, and nothing else. Idempotent: when everything is
# already installed it only queries dpkg (well under a second). Must run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libnlopt-cxx-dev libnlopt-dev libhdf5-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libomp-dev libsuitesparse-dev libopenblas0-pthread
  libopenmpi-dev openmpi-bin
  slurm-wlm munge
  python3 python3-matplotlib python3-numpy python3-h5py python3-pytest python3-pandas python3-setuptools python3-pip
  chromium chromium-driver fonts-liberation python3-selenium python3-meshio
  clang libclang-rt-14-dev clang-format
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 2; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
