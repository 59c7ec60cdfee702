#!/usr/bin/env bash
# Builds rcmik without the optional Ceres, NLopt and Ipopt backends
# (BUILD_DIR, default build-no-backends/) and runs its tests: the kinematics,
# the QP family and the command line must work without them (docs/library.md).
# Extra arguments go to the CMake configure step (e.g. -DRCMIK_WITH_IPOPT=ON).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build-no-backends}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DRCMIK_WITH_CERES=OFF \
  -DRCMIK_WITH_NLOPT=OFF -DRCMIK_WITH_IPOPT=OFF -DRCMIK_BUILD_BENCHMARKS=OFF \
  -DRCMIK_BUILD_PYTHON=OFF "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
"$build/bin/rcmik" solvers
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure
