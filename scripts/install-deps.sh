#!/usr/bin/env bash
# Installs the Debian packages nhdiff needs, only those that are missing.
set -euo pipefail
pkgs=(cmake ninja-build g++ make ccache libeigen3-dev libceres-dev libboost-dev libgtest-dev libgmock-dev
      libbenchmark-dev librandom123-dev libxsimd-dev libcli11-dev nlohmann-json3-dev libfmt-dev gnuplot-nox
      python3-sympy python3-dev python3-numpy python3-pytest python3-matplotlib pybind11-dev
      libopenmpi-dev openmpi-bin zlib1g-dev clang-format-14)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
