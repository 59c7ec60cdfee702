#!/usr/bin/env bash
# The full soak run (docs/reliability.md "Soak"): 100,000 points of the
# kc2_helix_rcm helix with hqp, wqp and nsp (arguments go to rcmik_soak, e.g.
# --points 20000 --solvers hqp). Builds rcmik_soak in BUILD_DIR (default:
# build/), prints one JSON line per solver; exits 1 if a check fails.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
bash "$root/tools/install_dependencies.sh"
cmake -S "$root" -B "$build" >/dev/null
cmake --build "$build" -j"$(nproc)" --target rcmik_soak >/dev/null
if [ "$#" -eq 0 ]; then set -- --points 100000; fi
"$build/bin/rcmik_soak" "$@"
