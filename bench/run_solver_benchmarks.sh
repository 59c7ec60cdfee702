#!/usr/bin/env bash
# Builds and runs bench/solver_benchmark (Release): one path point and one
# Step per registered solver on the four paper scenarios, manipulability off
# and on. Writes the JSON to $BUILD_DIR/solver_benchmark.json (default build/)
# and the median table to docs/solver_timings.md (or $1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${1:-$root/docs/solver_timings.md}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target solver_benchmark >/dev/null
json="$build/solver_benchmark.json"
"$build/bin/solver_benchmark" --benchmark_format=json --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true --benchmark_min_time=0.05 \
  --benchmark_out="$json" >/dev/null
commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
/usr/bin/python3 - "$json" "$commit" >"$out" <<'PY'
import collections, json, sys
d = json.load(open(sys.argv[1]))
ctx = d["context"]
rows = collections.OrderedDict()
for b in d["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    kind, solver, scenario, m = b["run_name"].split("/")
    row = rows.setdefault((solver, scenario), {})
    row[(kind, m.endswith("on"))] = b
def cell(row, kind, on, key="real_time", fmt="%.1f"):
    b = row.get((kind, on))
    return "" if b is None or key not in b else fmt % b[key]
print("# Per-path-point solver timings (generated)\n")
print("Written by `bash bench/run_solver_benchmarks.sh` at commit %s, %s, on %s "
      "(%d CPUs at %.0f MHz, load average %s). Medians of 5 repetitions of "
      "`bench/solver_benchmark`, wall time in microseconds: one Solve of path point 10 "
      "from the solver's own converged point 9 (tracked from the scenario's start, as in "
      "a control loop), and one Step (one control cycle, cycling over the first Step of "
      "points 1..10 from their tracked seeds; for the NLP solvers the linearised "
      "step of rcmik/solvers/nlp/point_nlp.h) there. `conv.` is the share of timed solves that "
      "converged (max_time_ms = 10). Machines are shared and noisy: compare rows of one "
      "file, not files.\n" % (
          sys.argv[2], ctx.get("date", "?"), ctx.get("host_name", "?"), ctx.get("num_cpus", 0),
          ctx.get("mhz_per_cpu", 0), ", ".join("%.2f" % x for x in ctx.get("load_avg", []))))
print("| solver | scenario | point, m off | point, m on | Step, m off | Step, m on "
      "| conv. off / on | iterations off / on |")
print("|---|---|---|---|---|---|---|---|")
for (solver, scenario), row in rows.items():
    print("| %s | %s | %s | %s | %s | %s | %s / %s | %s / %s |" % (
        solver, scenario, cell(row, "PathPoint", False), cell(row, "PathPoint", True),
        cell(row, "Step", False), cell(row, "Step", True),
        cell(row, "PathPoint", False, "converged", "%.2f"),
        cell(row, "PathPoint", True, "converged", "%.2f"),
        cell(row, "PathPoint", False, "solver_iterations", "%.0f"),
        cell(row, "PathPoint", True, "solver_iterations", "%.0f")))
PY
echo "$out"
