#!/usr/bin/env bash
# The main job: installs what is missing, builds, then runs every registered
# solver on the paper's four scenarios with manipulability optimisation off
# and on, and prints one table (interim, until `rcmik compare` lands: issue 5).
# Per-run points.csv files go to results/<scenario>/<solver>_<on|off>/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/tools/install_dependencies.sh"
bash "$root/tools/build.sh" >/dev/null
rcmik="${BUILD_DIR:-$root/build}/bin/rcmik"
out="$root/results"
mkdir -p "$out"
summaries="$out/summaries.jsonl"
: >"$summaries"
for scenario in kc1_helix_rcm kc2_helix_rcm kc1_lissajous kc2_lissajous; do
  for solver in $("$rcmik" solvers | cut -f1); do
    for m in off on; do
      echo "rcmik: $scenario $solver manipulability=$m" >&2
      "$rcmik" track --scenario "$root/data/scenarios/$scenario.yaml" --solver "$solver" \
        --manipulability "$m" --out "$out/$scenario/${solver}_$m" |
        /usr/bin/python3 -c 'import json, sys; print(json.dumps(json.load(sys.stdin)))' >>"$summaries"
    done
  done
done
/usr/bin/python3 - "$summaries" <<'PY'
import json, sys
runs = [json.loads(line) for line in open(sys.argv[1])]
print("| scenario | solver | manip. opt. | converged | avg m | max m | avg RCM error (mm) "
      "| avg pose error | median us | p95 us |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in runs:
    print("| %s | %s | %s | %d/%d | %.3f | %.3f | %.4f | %.1e | %.0f | %.0f |" % (
        r["scenario"], r["solver"], "on" if r["manipulability"] else "off", r["converged"],
        r["points"], r["avg_manipulability"], r["max_manipulability"],
        1e3 * r["avg_rcm_error_m"], r["avg_pose_error"], r["solve_us"]["median"],
        r["solve_us"]["p95"]))
PY
