#!/usr/bin/env bash
# Installs the Release build (BUILD_DIR, default build/) into a temporary
# prefix, then builds examples/downstream against it with find_package(rcmik)
# and runs it on KC-2; also imports the installed Python module from the
# prefix (docs/library.md).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$root/examples/downstream" -B "$work/downstream" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/downstream" -j"$(nproc)" >/dev/null
"$work/downstream/solve_one_point" "$root/data/urdf/kc2.urdf"
site="$(find "$work/prefix" -type d -name dist-packages | head -n 1)"
if [ -n "$site" ]; then
  PYTHONPATH="$site" /usr/bin/python3 -c \
    "import rcmik; print('python: rcmik from', rcmik.__file__.replace('$work', '<prefix>'), '-', len(rcmik.solvers()), 'solvers')"
fi
echo "rcmik: downstream example built and run against the installed package"
