#!/usr/bin/env bash
# Installs the Debian 12 packages rcmik needs, if any is missing (needs root).
# With the argument "fuzz", also clang and its libFuzzer runtime (for
# tools/run_fuzzers.sh only; the main build uses g++).
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev liburdfdom-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libceres-dev libnlopt-cxx-dev libnlopt-dev coinor-libipopt-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev liborocos-kdl-dev
  python3-numpy python3-matplotlib python3-yaml
  python3-dev python3-pybind11 pybind11-dev python3-pytest
  libopenmpi-dev openmpi-bin clang-format
)
if [ "${1:-}" = fuzz ]; then packages+=(clang libclang-rt-14-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "rcmik: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
