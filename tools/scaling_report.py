#!/usr/bin/python3
"""docs/scaling.md from the JSON of kinematics_benchmark (the Synthetic<n>/ rows)
and scaling_benchmark (Step/<solver>/<n>, PathPoint/<solver>/<n>).

Usage: /usr/bin/python3 tools/scaling_report.py KINEMATICS_JSON SOLVERS_JSON
           --commit C --load BEFORE AFTER --out docs/scaling.md --figure docs/figures/scaling.png

Fits log t = a + p log n by least squares on the medians (CPU time) per
series, over all sizes and over n >= 18, and writes the exponents p, the
median table and a log-log figure. Run by bench/run_scaling_benchmarks.sh.
Exits 2 if matplotlib is missing.
"""
import argparse
import collections
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("scaling_report.py: matplotlib is not installed (apt-get install python3-matplotlib)",
          file=sys.stderr)
    sys.exit(2)

UPPER_N = 18  # the second fit: n >= UPPER_N, where fixed costs weigh less

# (series key, label, figure panel)
KINEMATICS = [
    ("ForwardKinematicsTipJacobian", "rcmik FK + tip Jacobian", 0),
    ("ManipulabilityGradientAnalytic", "rcmik FK + J + exact gradient of m", 0),
    ("ManipulabilityGradientCentralDifference", "rcmik central-difference gradient of m (2n FK + J)", 0),
    ("KdlForwardKinematicsTipJacobian", "KDL FK + tip Jacobian", 0),
    ("KdlManipulabilityGradientCentralDifference", "KDL central-difference gradient of m (2n J)", 0),
]
# Manipulability optimisation on (panel 1) and off (panel 2).
SOLVERS = [("%s/%s/%s" % (kind, solver, m), "%s %s, m %s" % (solver, what, m[2:]), panel)
           for m, panel in (("m_on", 1), ("m_off", 2))
           for kind, solver, what in (("Step", "hqp", "Step"), ("Step", "nsp", "Step"),
                                      ("PathPoint", "hqp", "path point"),
                                      ("PathPoint", "nsp", "path point"),
                                      ("PathPoint", "nlopt", "path point"),
                                      ("PathPoint", "ipopt", "path point"))]


PER_ITERATION = [key for key, _, _ in SOLVERS if key.startswith("PathPoint/")]


def per_iteration(points):
    """The path point's time over its solver_iterations (of the last timed solve), per n."""
    out = {}
    for n, b in points.items():
        c = dict(b)
        c["cpu_time"] = b["cpu_time"] / max(b.get("solver_iterations", 1), 1)
        out[n] = c
    return out


def medians(path):
    """run_name -> median aggregate, and the JSON context."""
    d = json.load(open(path))
    return {b["run_name"]: b for b in d["benchmarks"] if b.get("aggregate_name") == "median"}, d["context"]


def series(kin, sol):
    """key -> {n: median benchmark}."""
    out = collections.OrderedDict((k, {}) for k, _, _ in KINEMATICS + SOLVERS)
    for name, b in kin.items():
        chain, what = name.split("/", 1)
        if chain.startswith("Synthetic") and what in out:
            out[what][int(chain[len("Synthetic"):])] = b
    for name, b in sol.items():
        kind, solver, m, n = name.split("/")
        key = "/".join((kind, solver, m))
        if key in out:
            out[key][int(n)] = b
    return out


def ns_of(points):
    return sorted(points)


def to_us(b, key="cpu_time"):
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
    return b[key] * scale


def valid(b):
    """A path point whose timed solves or tracked seeds did not all converge is left out of the fit."""
    if "converged" in b and b["converged"] < 1.0:
        return False
    if "seeds_converged" in b and b["seeds_converged"] < 10:
        return False
    return True


def fit(points, n_min=0):
    """Least squares of log t on log n: (exponent, R^2) or None with fewer than 3 sizes."""
    xs = [math.log(n) for n in ns_of(points) if n >= n_min and valid(points[n])]
    ys = [math.log(to_us(points[n])) for n in ns_of(points) if n >= n_min and valid(points[n])]
    if len(xs) < 3:
        return None
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    p = sxy / sxx
    a = my - p * mx
    ss_res = sum((y - a - p * x) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    return p, (1.0 - ss_res / ss_tot) if ss_tot > 0 else 1.0, a


def fmt_us(t):
    return "%.3g" % t if t < 100 else "%.0f" % t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("kinematics_json")
    ap.add_argument("solvers_json")
    ap.add_argument("--commit", default="unknown")
    ap.add_argument("--load", nargs=2, default=["?", "?"])
    ap.add_argument("--out", required=True)
    ap.add_argument("--figure", required=True)
    args = ap.parse_args()
    kin, ctx = medians(args.kinematics_json)
    sol, ctx_solvers = medians(args.solvers_json)
    data = series(kin, sol)
    labels = {k: label for k, label, _ in KINEMATICS + SOLVERS}
    panel_of = {k: panel for k, _, panel in KINEMATICS + SOLVERS}
    sizes = sorted({n for points in data.values() for n in points})

    # ---- figure ----
    os.makedirs(os.path.dirname(args.figure), exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(18, 5.6))
    fits = {}
    for key, points in data.items():
        if not points:
            continue
        ax = axes[panel_of[key]]
        ns = ns_of(points)
        f = fit(points)
        fits[key] = (f, fit(points, UPPER_N))
        line, = ax.plot(ns, [to_us(points[n]) for n in ns], "o-",
                        label=labels[key] + ("" if f is None else "  (p = %.2f)" % f[0]))
        bad = [n for n in ns if not valid(points[n])]
        if bad:
            ax.plot(bad, [to_us(points[n]) for n in bad], "x", color="red", markersize=10)
        if f is not None:
            ax.plot(ns, [math.exp(f[2]) * n ** f[0] for n in ns], "--", color=line.get_color(),
                    linewidth=0.8)
    for ax, title in zip(axes, ("Kinematics (one call)",
                                "Solvers, manipulability on (one Step, one path point)",
                                "Solvers, manipulability off")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(sizes)
        ax.set_xticklabels([str(n) for n in sizes])
        ax.minorticks_off()
        ax.set_xlabel("joints n")
        ax.set_ylabel("median CPU time per call (us)")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7.5, loc="upper left")
    fig.suptitle("Cost against chain length, synthetic chains (commit %s); dashed: least-squares fit "
                 "t ~ n^p" % args.commit.split()[0], fontsize=10)
    fig.tight_layout()
    fig.savefig(args.figure, dpi=80)

    # ---- page ----
    rel_figure = os.path.relpath(args.figure, os.path.dirname(args.out))
    o = []
    w = o.append
    w("# Cost against chain length (generated)\n")
    def one_minute(load):
        try:
            return float(load.split()[0])
        except (ValueError, IndexError):
            return float("inf")
    cpus = ctx.get("num_cpus", 0)
    # The 1-minute load before the runs (after them it includes the benchmark's own core).
    if one_minute(args.load[0]) >= 0.5 * max(cpus, 1):
        sharing = ("**The machine was shared**: other jobs ran on the same cores (the load "
                   "averages above), so absolute times are pessimistic and noisy")
    else:
        sharing = ("The 1-minute load before the runs shows no other job on these cores; the "
                   "virtual machine's host still varies from run to run, so absolute times are "
                   "noisy")
    w("Written by `bash bench/run_scaling_benchmarks.sh` (issue 14 item 4) at commit %s, %s, on %s "
      "(%d CPUs at %.0f MHz; 1/5/15-minute load average %s before the runs, %s after). "
      "%s; all numbers here come from this one run. Tables "
      "and fits use the median CPU time of 5 repetitions (less affected by the load than wall "
      "time, which is in the JSON: `BUILD_DIR/scaling_kinematics.json`, "
      "`BUILD_DIR/scaling_solvers.json`).\n" % (
          args.commit, ctx.get("date", "?"), ctx.get("host_name", "?"), cpus,
          ctx.get("mhz_per_cpu", 0), args.load[0], args.load[1], sharing))
    w("## The chains\n")
    w("`tests/support/synthetic_chain.h`: the Kinova Gen3 arm and the 0.28 m tool shaft of KC-1 "
      "(`data/urdf/kc1.urdf` up to `interface_link`) carrying a generated tool of k = n - 7 revolute "
      "joints, alternately pitch and yaw, 8 mm apart (KC-2's pitch spacing), limits +-pi/4, tip "
      "15 mm past the last joint; n = %s. The configuration q_ref is KC's q0 on the arm with the "
      "tool bent evenly (0.4 rad of pitch and 0.2 rad of yaw in total, whatever k). The RCM "
      "shaft runs from `interface_link` to the first tool joint, and the trocar is placed on it "
      "at q_ref (60 %% of the way down), so the RCM holds exactly there; the path is a helix of the "
      "tip (paper eq. 22, radius 0.015 m, 0.01 m rise per turn, 25 points per turn) starting at "
      "the tip pose at q_ref, with the orientation of q_ref. `kdl_agreement_test` checks every "
      "chain's FK and Jacobians against orocos-kdl and that the trocar and path[0] come from "
      "FK at q_ref.\n" % ", ".join(str(n) for n in sizes))
    w("## What is timed\n")
    w("- Kinematics (`bench/kinematics_benchmark.cc`, at q_ref): rcmik's FK + tip Jacobian; FK + "
      "J + the exact manipulability gradient (`rcmik/kinematics/manipulability.h`); central "
      "differences of m (2n times FK + J + m, step 1e-6); and orocos-kdl on the same chain "
      "(`ChainFkSolverPos_recursive` + `ChainJntToJacSolver`; central differences of "
      "sqrt(det(J J^T)) with 2n `JntToJac`).")
    w("- Solvers (`bench/scaling_benchmark.cc`, rcmik's default settings with the manipulability "
      "optimisation on (m on, the default) and off (m off), each solver's default task layout "
      "with the RCM): one Step of hqp and nsp (the first Step of each of points 1-10 in turn, "
      "from their tracked seeds: one repeated (q, target) would time the QP backend's reuse of "
      "an unchanged factorisation), and one path point (Solve of point 10 from the "
      "solver's own converged point 9, tracked from q_ref) of hqp, nsp, nlopt and ipopt, "
      "through the solver registry; max_time_ms = 1e3 so that iterations, not the clock, end "
      "a solve. A path point counts the solver's iterations, which change with n (the "
      "per-iteration time is in the tables too; it is the path point's time over the "
      "iterations of its last timed solve). Sizes where a timed solve or one of the 10 "
      "tracked points before it did not converge are marked and left out of the fits.\n")
    w("![time against n](%s)\n" % rel_figure)
    w("## Fitted exponents p (t ~ n^p, least squares on log-log)\n")
    w("| series | p, n = %d-%d | R^2 | p, n >= %d | R^2 | t(n=%d) us | t(n=%d) us | ratio |" % (
        sizes[0], sizes[-1], UPPER_N, sizes[0], sizes[-1]))
    w("|---|---|---|---|---|---|---|---|")
    rows = [(key, labels[key], points) for key, points in data.items() if points]
    rows += [(key + "/per_iteration", labels[key] + " per iteration", per_iteration(data[key]))
             for key in PER_ITERATION if data.get(key)]
    for key, label, points in rows:
        full, upper = fit(points), fit(points, UPPER_N)
        lo, hi = points.get(sizes[0]), points.get(sizes[-1])
        w("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
            label,
            "-" if full is None else "%.2f" % full[0], "-" if full is None else "%.3f" % full[1],
            "-" if upper is None else "%.2f" % upper[0], "-" if upper is None else "%.3f" % upper[1],
            "-" if lo is None else fmt_us(to_us(lo)), "-" if hi is None else fmt_us(to_us(hi)),
            "-" if lo is None or hi is None else "%.1f" % (to_us(hi) / to_us(lo))))
    w("")
    loose = [label for key, label, points in rows if fit(points) and fit(points)[1] < 0.9]
    if loose:
        w("R^2 below 0.9 over n = %d-%d (%s): a power law does not describe these series over the "
          "range (their iteration counts change with n, or a cost that does not grow with n "
          "dominates); read their medians and per-iteration rows rather than p.\n" % (
              sizes[0], sizes[-1], "; ".join(loose)))
    w("## Medians (CPU time, us)\n")
    w("| series | " + " | ".join("n = %d" % n for n in sizes) + " |")
    w("|---|" + "---|" * len(sizes))
    for key, points in data.items():
        if not points:
            continue
        cells = []
        for n in sizes:
            b = points.get(n)
            if b is None:
                cells.append("")
                continue
            cell = fmt_us(to_us(b))
            if "solver_iterations" in b:
                cell += " (%d it)" % b["solver_iterations"]
            if b.get("seed_joints_at_limits", 0) > 0:
                cell += " (%d joints at limits)" % b["seed_joints_at_limits"]
            if not valid(b):
                cell += " **not converged**"
            cells.append(cell)
        w("| %s | %s |" % (labels[key], " | ".join(cells)))
    for key in PER_ITERATION:
        points = per_iteration(data.get(key, {}))
        if points:
            w("| %s per iteration | %s |" % (labels[key], " | ".join(
                fmt_us(to_us(points[n])) if n in points else "" for n in sizes)))
    w("")
    kdl_ratio = [(n, to_us(data["KdlForwardKinematicsTipJacobian"][n]) /
                  to_us(data["ForwardKinematicsTipJacobian"][n]))
                 for n in sizes if n in data.get("KdlForwardKinematicsTipJacobian", {})
                 and n in data.get("ForwardKinematicsTipJacobian", {})]
    if kdl_ratio:
        w("KDL / rcmik, FK + tip Jacobian (CPU medians of this run): " +
          ", ".join("n = %d: %.1f" % r for r in kdl_ratio) +
          ". docs/kinematics_benchmarks.md has the side-by-side table on KC-1 and KC-2.\n")
    w("## Reproduce\n")
    w("```\nbash bench/run_scaling_benchmarks.sh          # BUILD_DIR=build by default; writes "
      "this page and %s\n```\n" % os.path.relpath(args.figure, os.path.dirname(os.path.dirname(
          os.path.abspath(args.out)))))
    w("which runs `kinematics_benchmark --benchmark_filter=^Synthetic` and `scaling_benchmark` "
      "with `--benchmark_repetitions=5 --benchmark_report_aggregates_only=true` and JSON output, "
      "then `tools/scaling_report.py` on the two JSON files. Google Benchmark reports "
      "`library_build_type: %s` (that is the Debian package of the harness); rcmik is compiled in "
      "Release.\n" % ctx.get("library_build_type", "?"))
    open(args.out, "w").write("\n".join(o))


if __name__ == "__main__":
    main()
