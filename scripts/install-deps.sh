#!/usr/bin/env bash
# Installs the Debian 12 packages hhv builds and tests with; installs only what is missing, so it is
# cheap to run before every build. Works as root or through sudo.
set -euo pipefail

packages=(
  g++ cmake make pkg-config
  libeigen3-dev libhdf5-dev hdf5-tools libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libfuzzer-14-dev
  libnlopt-cxx-dev coinor-libipopt-dev libfftw3-dev
  libopenmpi-dev openmpi-bin
  libsundials-dev libslicot-dev
  python3-h5py python3-matplotlib python3-numpy python3-scipy
  python3-dev pybind11-dev python3-pybind11 python3-pytest
  chromium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
