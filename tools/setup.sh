#!/usr/bin/env bash
# Installs the Debian packages bubblesim needs to build, test and plot.
# Idempotent and non-interactive: packages already present are skipped.
# BUBBLESIM_BLENDER=1 also installs Blender (large; for tools/blender_frames.py and the ctest
# label blender, which skips without it).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libopenvdb-dev libopenvdb-tools python3-openvdb python3-numpy
  libboost-iostreams-dev libtbb-dev libblosc-dev zlib1g-dev
  libeigen3-dev nlohmann-json3-dev libcli11-dev libmuparser-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-jsonschema python3-scipy
  clang libclang-rt-dev
)
if [[ ${BUBBLESIM_BLENDER:-0} == 1 ]]; then packages+=(blender); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
