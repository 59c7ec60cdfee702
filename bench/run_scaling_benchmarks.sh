#!/usr/bin/env bash
# Cost against chain length (issue 14 item 4): builds kinematics_benchmark
# and scaling_benchmark (Release), runs them on the synthetic 9-40 joint
# chains of tests/support/synthetic_chain.h with JSON output (5 repetitions,
# aggregates only), then tools/scaling_report.py fits the log-log exponents,
# draws the figure and writes the page.
#
# Usage: bench/run_scaling_benchmarks.sh [OUT_MD]
#   OUT_MD defaults to docs/scaling.md; the figure goes to figures/scaling.png
#   next to it. BUILD_DIR (default build/) is the build directory. The commit
#   recorded is the source tree's HEAD (RCMIK_COMMIT when it is no git tree,
#   e.g. a `git archive` export).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${1:-$root/docs/scaling.md}"
figure="$(dirname "$out")/figures/scaling.png"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"${RCMIK_BUILD_JOBS:-2}" --target kinematics_benchmark scaling_benchmark >/dev/null
commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo "${RCMIK_COMMIT:-unknown}")"
if git -C "$root" rev-parse HEAD >/dev/null 2>&1 && [ -n "$(git -C "$root" status --porcelain -- rcmik bench tests/support)" ]; then
  commit="$commit (with uncommitted changes under rcmik/, bench/ or tests/support/)"
fi
flags=(--benchmark_format=json --benchmark_out_format=json --benchmark_repetitions=5
       --benchmark_report_aggregates_only=true)
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
"$build/bin/kinematics_benchmark" "${flags[@]}" --benchmark_filter='^Synthetic' \
  --benchmark_out="$build/scaling_kinematics.json" >/dev/null
"$build/bin/scaling_benchmark" "${flags[@]}" --benchmark_out="$build/scaling_solvers.json" >/dev/null
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 "$root/tools/scaling_report.py" "$build/scaling_kinematics.json" \
  "$build/scaling_solvers.json" --commit "$commit" --load "$load_before" "$load_after" \
  --out "$out" --figure "$figure"
echo "$out"
