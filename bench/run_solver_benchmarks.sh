#!/usr/bin/env bash
# Builds and runs the per-path-point solver benchmark (Release) and prints a
# median table. JSON: $BUILD_DIR/solver_benchmark.json (default build/).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target solver_benchmark >/dev/null
json="$build/solver_benchmark.json"
"$build/bin/solver_benchmark" --benchmark_format=json --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true --benchmark_min_time=0.05 \
  --benchmark_out="$json" >/dev/null
echo "$json"
/usr/bin/python3 - "$json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print("| benchmark | median (us) | converged | solver iterations |")
print("|---|---|---|---|")
for b in d["benchmarks"]:
    if b.get("aggregate_name") == "median":
        conv = b.get("converged")
        its = b.get("solver_iterations")
        print("| %s | %.2f | %s | %s |" % (b["run_name"], b["real_time"],
              "" if conv is None else "%.0f%%" % (100 * conv),
              "" if its is None else "%.0f" % its))
PY
