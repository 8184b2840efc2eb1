#!/usr/bin/env bash
# Installs the Debian packages Mix-ME needs. Idempotent: installs only what is missing.
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev libqhull-dev libeigen3-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev
  libfmt-dev libspdlog-dev libhdf5-dev nlohmann-json3-dev libhwy-dev
  libopenmpi-dev openmpi-bin
  libosmesa6-dev ffmpeg
  python3 python3-matplotlib python3-h5py python3-pandas python3-numpy python3-yaml
  python3-dev pybind11-dev python3-pytest python3-tqdm
  zlib1g-dev libjs-three chromium
  flake8 clang-format-14 clang-tidy-14
)
# Optional: libtorch, only the reference of bench/gradients_bench.cc (cmake -DMIXME_BENCH_TORCH=ON).
if [ "${MIXME_BENCH_TORCH:-0}" = 1 ]; then PACKAGES+=(libtorch-dev); fi
missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "mixme: installing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq "${missing[@]}"
