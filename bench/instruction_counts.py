"""Instructions per path point of `rcmik track`, counted by callgrind.

The wall clock of a shared machine moves by 10 % from run to run; the
instruction count of a solve does not, as long as no solve is cut by the
clock. So each scenario file is copied with `solver.max_time_ms: 1.0e6`
(and its relative paths made absolute), `rcmik track` runs under
`valgrind --tool=callgrind`, and the count is the inclusive count of
`TrackPath` minus that of its `StartConfiguration` (the common start solve,
docs/scenarios.md "start"), divided by the number of points.

With --base, the same runs are made with a second binary and the ratio is
printed: the A/B comparisons of docs/qp_backend.md and
docs/solver_benchmarks.md. Usage: bench/run_instruction_counts.sh.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The paper's four files, the conflict case, the robot set and the files with
# constraints or a moving trocar: the 16 files of the measurements in docs/.
DEFAULT_SCENARIOS = [
    "kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous", "kc2_lissajous",
    "kc1_conflict_rcm", "iiwa_insertion_helix_rcm", "iiwa_insertion_lissajous",
    "panda_wrist_helix_rcm", "panda_wrist_lissajous", "ur5e_wrist_helix_rcm",
    "ur5e_wrist_lissajous", "xarm7_wrist3_helix_rcm", "xarm7_wrist3_lissajous",
    "kc2_helix_tissue_plane", "kc1_helix_sphere", "kc2_helix_breathing",
]
PATH_KEYS = ("urdf", "file", "csv")


def unclocked_copy(scenario, out_dir):
    """The scenario file with solver.max_time_ms 1e6 and absolute file paths.

    Edited as text, not re-dumped: the copy keeps the file's own scalars
    (yaml-cpp and PyYAML do not read every number alike).
    """
    source = os.path.join(ROOT, "data", "scenarios", scenario + ".yaml")
    directory = os.path.dirname(source)
    with open(source) as f:
        text = f.read()
    key = r"^([ \t]*(?:%s):[ \t]*)([^\s#/][^\s#]*)" % "|".join(PATH_KEYS)
    text = re.sub(key, lambda m: m.group(1) + os.path.normpath(os.path.join(directory, m.group(2))),
                  text, flags=re.M)
    if re.search(r"^solver:[ \t]*$", text, flags=re.M) is None:
        text += "\nsolver:\n  max_time_ms: 1.0e6\n"
    elif re.search(r"^[ \t]+max_time_ms:", text, flags=re.M):
        text = re.sub(r"^([ \t]+max_time_ms:[ \t]*)[^\s#]+", r"\g<1>1.0e6", text, flags=re.M)
    else:
        text = re.sub(r"^solver:[ \t]*$", "solver:\n  max_time_ms: 1.0e6", text, count=1, flags=re.M)
    if float(yaml.safe_load(text)["solver"]["max_time_ms"]) != 1.0e6:  # PyYAML: a string
        sys.exit("could not set solver.max_time_ms in a copy of " + source)
    path = os.path.join(out_dir, scenario + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def inclusive_counts(callgrind_file):
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", callgrind_file],
                          check=True, capture_output=True, text=True).stdout
    counts = {}
    for line in text.splitlines():
        match = re.match(r"\s*([\d,]+)\s.*rcmik::(TrackPath|StartConfiguration)\(", line)
        if match and match.group(2) not in counts:
            counts[match.group(2)] = int(match.group(1).replace(",", ""))
    return counts


def measure(binary, scenario_file, solver, manipulability, work_dir):
    command = [binary, "track", "--solver", solver, "--manipulability", manipulability,
               "--scenario", scenario_file]
    out = os.path.join(work_dir, "callgrind.out")
    # One run: valgrind writes to stderr, the track summary (JSON) to stdout;
    # with no clock in the solves, iterations and m are those of a plain run.
    valgrind = ["valgrind", "-q", "--tool=callgrind", "--callgrind-out-file=" + out]
    run = subprocess.run(valgrind + command, check=True, capture_output=True, text=True)
    summary = json.loads(run.stdout)
    counts = inclusive_counts(out)
    os.remove(out)
    if "TrackPath" not in counts:
        sys.exit("no TrackPath in the callgrind output of %s (is %s built with symbols?)"
                 % (" ".join(command), binary))
    points = summary["points"]
    return {
        "instructions_per_point": (counts["TrackPath"] - counts.get("StartConfiguration", 0))
        / points,
        "converged": summary["converged"],
        "points": points,
        "avg_iterations": summary["avg_iterations"],
        "avg_manipulability": summary["avg_manipulability"],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "rcmik"))
    parser.add_argument("--base", help="a second rcmik binary: adds the ratio binary / base")
    parser.add_argument("--solvers", default="hqp,hqp3,wqp,nsp")
    parser.add_argument("--scenarios", default=",".join(DEFAULT_SCENARIOS))
    parser.add_argument("--manipulability", default="on", choices=["on", "off"])
    parser.add_argument("--json", help="also write the measurements to this file")
    args = parser.parse_args()

    rows = []
    with tempfile.TemporaryDirectory() as work_dir:
        for scenario in args.scenarios.split(","):
            copy = unclocked_copy(scenario, work_dir)
            for solver in args.solvers.split(","):
                try:
                    row = measure(args.binary, copy, solver, args.manipulability, work_dir)
                except subprocess.CalledProcessError as error:
                    # A solver that does not take the scenario's stack (nsp with
                    # distance constraints) exits non-zero: no row.
                    print("skipped %s %s: %s" % (scenario, solver,
                                                 (error.stderr or "").strip()[:120]),
                          file=sys.stderr)
                    continue
                row.update(scenario=scenario, solver=solver)
                if args.base:
                    base = measure(args.base, copy, solver, args.manipulability, work_dir)
                    row["base"] = base
                rows.append(row)
                print("%s %s done" % (scenario, solver), file=sys.stderr)

    header = "| scenario | solver | converged | iterations | avg m | instructions per point |"
    rule = "|---|---|---|---|---|---|"
    if args.base:
        header += " base: converged, iterations, avg m | base instructions | ratio |"
        rule += "---|---|---|"
    print(header)
    print(rule)
    for r in rows:
        line = "| %s | %s | %d/%d | %.2f | %.6f | %.0f |" % (
            r["scenario"], r["solver"], r["converged"], r["points"], r["avg_iterations"],
            r["avg_manipulability"], r["instructions_per_point"])
        if args.base:
            b = r["base"]
            line += " %d, %.2f, %.6f | %.0f | %.3f |" % (
                b["converged"], b["avg_iterations"], b["avg_manipulability"],
                b["instructions_per_point"],
                r["instructions_per_point"] / b["instructions_per_point"])
        print(line)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
