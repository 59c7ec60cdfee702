#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs ctest.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/tools/install_dependencies.sh"
bash "$root/tools/build.sh" "$@"
ctest --test-dir "${BUILD_DIR:-$root/build}" -j"$(nproc)" --output-on-failure
