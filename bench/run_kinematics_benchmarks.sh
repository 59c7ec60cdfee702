#!/usr/bin/env bash
# Builds bench/kinematics_benchmark in Release and runs it with 5 repetitions,
# aggregates only (KC-1, KC-2, the synthetic chains; rcmik and, when built
# with orocos-kdl, KDL in the same run). Prints the path of the JSON result
# and, if python3 is available, the medians, the analytic / central-difference
# ratios and the KDL / rcmik ratios (CPU-time medians).
#
# Last, the markdown table of docs/kinematics_benchmarks.md ("Results").
#
# Usage: bench/run_kinematics_benchmarks.sh [BUILD_DIR] [extra benchmark flags...]
#   BUILD_DIR defaults to <repo>/build-kin.
#        bench/run_kinematics_benchmarks.sh RESULT.json   (summarise an earlier run only)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ "${1:-}" == *.json ]]; then
  json="$1"
else
  build_dir="${1:-${repo}/build-kin}"
  shift || true
  jobs="${RCMIK_BUILD_JOBS:-2}"

  cmake -S "${repo}" -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "${build_dir}" -j"${jobs}" --target kinematics_benchmark >/dev/null

  json="${build_dir}/kinematics_benchmark.json"
  "${build_dir}/bin/kinematics_benchmark" \
    --benchmark_format=json --benchmark_out="${json}" --benchmark_out_format=json \
    --benchmark_repetitions=5 --benchmark_report_aggregates_only=true "$@" >/dev/null
fi

echo "JSON: ${json}"

if [ -x /usr/bin/python3 ]; then
  /usr/bin/python3 - "${json}" <<'EOF'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
median = {r["run_name"]: r for r in runs if r.get("aggregate_name") == "median"}
cv = {r["run_name"]: r for r in runs if r.get("aggregate_name") == "cv"}
print(f"{'benchmark (median of repetitions)':50s} {'real ns':>10s} {'cpu ns':>10s} {'cpu cv':>8s}")
for name, r in median.items():
    spread = cv[name]["cpu_time"] * 100 if name in cv else float("nan")
    print(f"{name:50s} {r['real_time']:10.1f} {r['cpu_time']:10.1f} {spread:7.1f}%")
chains = list(dict.fromkeys(name.split("/")[0] for name in median))
for chain in chains:
    a = median.get(f"{chain}/ManipulabilityGradientAnalytic")
    fd = median.get(f"{chain}/ManipulabilityGradientCentralDifference")
    if a and fd:
        print(f"{chain}: analytic / central difference = {a['cpu_time'] / fd['cpu_time']:.4f} "
              f"(central difference is {fd['cpu_time'] / a['cpu_time']:.1f}x slower)")
# orocos-kdl side by side (present when the benchmark was built with orocos_kdl).
def ratio(chain, num, den):
    n, d = median.get(f"{chain}/{num}"), median.get(f"{chain}/{den}")
    return f"{n['cpu_time'] / d['cpu_time']:6.2f}" if n and d else "     -"
if any("/Kdl" in name for name in median):
    print(f"{'chain':14s} {'KDL/rcmik FK+J':>15s} {'KDL CD/rcmik CD':>16s} {'KDL CD/rcmik exact':>19s}")
    for chain in chains:
        print(f"{chain:14s} {ratio(chain, 'KdlForwardKinematicsTipJacobian', 'ForwardKinematicsTipJacobian'):>15s} "
              f"{ratio(chain, 'KdlManipulabilityGradientCentralDifference', 'ManipulabilityGradientCentralDifference'):>16s} "
              f"{ratio(chain, 'KdlManipulabilityGradientCentralDifference', 'ManipulabilityGradientAnalytic'):>19s}")
# The table of docs/kinematics_benchmarks.md: CPU-time medians, ns.
FK_J, FD, EXACT = "ForwardKinematicsTipJacobian", "ManipulabilityGradientCentralDifference", "ManipulabilityGradientAnalytic"
KDL_FK_J, KDL_FD = "KdlForwardKinematicsTipJacobian", "KdlManipulabilityGradientCentralDifference"
columns = [("FK", "ForwardKinematics"), ("FK + J", FK_J), ("KDL FK + J", KDL_FK_J),
           ("KDL / rcmik FK + J", (KDL_FK_J, FK_J)), ("exact gradient", EXACT),
           ("central diff.", FD), ("KDL central diff.", KDL_FD),
           ("KDL / rcmik central diff.", (KDL_FD, FD)), ("KDL central diff. / exact", (KDL_FD, EXACT))]
print()
print("| chain | n | " + " | ".join(label for label, _ in columns) + " |")
print("|---|---|" + "---|" * len(columns))
for chain in chains:
    cells = []
    for label, key in columns:
        if isinstance(key, tuple):
            cells.append(ratio(chain, *key).strip())
        else:
            r = median.get(f"{chain}/{key}")
            cells.append("-" if r is None else f"{r['cpu_time']:.0f}")
    joints = median.get(f"{chain}/ForwardKinematics", {}).get("joints", 0)
    print(f"| {chain} | {joints:.0f} | " + " | ".join(cells) + " |")
EOF
fi
