#!/usr/bin/env bash
# Builds and runs bench/qp_benchmark (Release) and writes its median table
# into docs/qp_backend.md (or $1) between the qp_benchmark markers. The JSON
# goes to $BUILD_DIR/qp_benchmark.json (default build/).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
doc="${1:-$root/docs/qp_backend.md}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target qp_benchmark >/dev/null
json="$build/qp_benchmark.json"
"$build/bin/qp_benchmark" --benchmark_format=json --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true --benchmark_out="$json" >/dev/null
commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
native="$(grep -E '^RCMIK_NATIVE_ARCH:' "$build/CMakeCache.txt" 2>/dev/null | cut -d= -f2 || echo '?')"
/usr/bin/python3 - "$json" "$commit" "$native" "$doc" <<'PY'
import json, re, sys
path, commit, native, doc = sys.argv[1:]
d = json.load(open(path))
ctx = d["context"]
med = {}
for b in d["benchmarks"]:
    if b.get("aggregate_name") == "median":
        med[b["run_name"]] = b
names = ["IK 9 joints (18 var, 18 rows)", "IK 11 joints (22 var, 20 rows)",
         "IK 24 var, 48 rows", "dense 24 var, 48 rows"]
def get(kind, shape, key="real_time", scale=1.0, fmt="%.2f"):
    b = med.get("BM_%s/shape:%d" % (kind, shape))
    return "" if b is None or key not in b else fmt % (b[key] * scale)
lines = []
lines.append("Written by `bash bench/run_qp_benchmark.sh` at commit %s, %s, on %s (%d CPUs at "
             "%.0f MHz, load average %s; RCMIK_NATIVE_ARCH=%s). Medians of 5 repetitions, wall "
             "time. Machines are shared and noisy: compare the columns of one run, not runs." % (
                 commit, ctx.get("date", "?"), ctx.get("host_name", "?"), ctx.get("num_cpus", 0),
                 ctx.get("mhz_per_cpu", 0), ", ".join("%.2f" % x for x in ctx.get("load_avg", [])),
                 native))
lines.append("")
lines.append("| problem | cold (µs) | warm (µs) | warm, H and A moving (µs) | Ipopt cold (ms) "
             "| Ipopt, control-loop pool (ms) | dual steps cold / warm / moving "
             "| active-set changes cold / warm / moving | warm solves reusing the factorisation |")
lines.append("|---|---|---|---|---|---|---|---|---|")
for shape, name in enumerate(names):
    lines.append("| %s | %s | %s | %s | %s | %s | %s / %s / %s | %s / %s / %s | %s |" % (
        name, get("GoldfarbIdnaniCold", shape), get("GoldfarbIdnaniWarm", shape),
        get("GoldfarbIdnaniWarmMoving", shape), get("IpoptCold", shape, scale=1e-3),
        get("IpoptControlLoop", shape, scale=1e-3),
        get("GoldfarbIdnaniCold", shape, "qp_iterations", fmt="%.1f"),
        get("GoldfarbIdnaniWarm", shape, "qp_iterations", fmt="%.2f"),
        get("GoldfarbIdnaniWarmMoving", shape, "qp_iterations", fmt="%.2f"),
        get("GoldfarbIdnaniCold", shape, "active_set_changes", fmt="%.1f"),
        get("GoldfarbIdnaniWarm", shape, "active_set_changes", fmt="%.2f"),
        get("GoldfarbIdnaniWarmMoving", shape, "active_set_changes", fmt="%.2f"),
        get("GoldfarbIdnaniWarm", shape, "reused", scale=100, fmt="%.0f %%")))
begin, end = "<!-- qp_benchmark:begin -->", "<!-- qp_benchmark:end -->"
text = open(doc).read()
if begin not in text or end not in text:
    sys.exit("%s has no %s ... %s section" % (doc, begin, end))
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open(doc, "w").write(head + begin + "\n" + "\n".join(lines) + "\n" + end + tail)
PY
echo "$doc"
