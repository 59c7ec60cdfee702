#!/usr/bin/env bash
# Instructions per path point of `rcmik track` under callgrind, on copies of
# the scenario files whose clock never cuts a solve (bench/instruction_counts.py).
# Builds rcmik (Release) in $BUILD_DIR (default build/); arguments go to the
# script, e.g. --base /path/to/other/rcmik --solvers hqp --scenarios kc2_helix_rcm.
# Prints a markdown table; installs valgrind if it is missing.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
if ! command -v valgrind >/dev/null || ! command -v callgrind_annotate >/dev/null; then
  apt-get install -y --no-install-recommends valgrind >/dev/null
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target rcmik_app >/dev/null
exec /usr/bin/python3 "$root/bench/instruction_counts.py" --binary "$build/bin/rcmik" "$@"
