#!/usr/bin/python3
"""Figures of an `rcmik compare` output directory (the paper's Figs. 1-7).

Usage: /usr/bin/python3 tools/plot_results.py DIR [--conflict SCENARIO]...
           [--obstacle SCENARIO]... [--breathing SCENARIO]...

--conflict names a pose/RCM conflict scenario (`rcmik compare` passes
kc1_conflict_rcm when it ran it): it gets its own figure, the RCM error and
the pose error per path point per solver (log scale). --obstacle names a
scenario with distance constraints: its figure is the clearance
(min_clearance_m) per path point per solver. --breathing names a scenario
with a moving trocar: its figure is the trocar's displacement and the RCM
error per path point per solver. All three are left out of the paper's
manipulability figures (Figs. 3-6). Solvers that refused a scenario
(summary.json "refused") have no run and are left out of its figures. Reads DIR/summary.json and each run's DIR/<scenario>/<solver>_<off|on>/points.csv
and geometry.csv (rcmik/solvers/tracking.h and cli/track_command.h document the columns;
they are read by name), writes PNGs into
DIR/figures/ and DIR/figures/figures.json, the list of [{"file", "caption"}]
that `rcmik compare` embeds in results.md. Exits 2 if matplotlib is missing.
"""
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_results.py: matplotlib is not installed (apt-get install python3-matplotlib)",
          file=sys.stderr)
    sys.exit(2)

DPI = 80
OFF_COLOUR, ON_COLOUR = "tab:red", "tab:blue"  # the paper: red without, blue with optimisation


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run_dir(root, run):
    return os.path.join(root, run["scenario"], run["solver"] + ("_on" if run["manipulability"] else "_off"))


def ordered(items):
    """Unique items in first-seen order."""
    seen = []
    for item in items:
        if item not in seen:
            seen.append(item)
    return seen


def panels(count, columns, width, height, sharey=False):
    """A figure with `count` panels on a grid `columns` wide; returns it and the used axes."""
    rows, cols = int(math.ceil(count / columns)), min(count, columns)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False,
                             sharey=sharey)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:count])


def save(fig, out, name, top=1.0):
    fig.tight_layout(rect=(0, 0, 1, top))
    fig.savefig(os.path.join(out, name), dpi=DPI)
    plt.close(fig)
    return name


def manipulability_per_point(root, runs, scenario, solvers, out):
    """Figs. 3 and 5: m per path point, without and with optimisation, one panel per solver."""
    fig, axes = panels(len(solvers), 4, 3.2, 2.4, sharey=True)
    for ax, solver in zip(axes, solvers):
        for on, colour, label in ((False, OFF_COLOUR, "without opt."), (True, ON_COLOUR, "with opt.")):
            run = runs.get((scenario, solver, on))
            if run is None:
                continue
            points = read_csv(os.path.join(run_dir(root, run), "points.csv"))
            ax.plot([int(p["index"]) for p in points], [float(p["manipulability"]) for p in points],
                    color=colour, label=label, linewidth=1.2)
        ax.set_title(solver, fontsize=9)
        ax.set_xlabel("path point", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("manipulability m", fontsize=8)
    axes[0].legend(fontsize=7)
    fig.suptitle(scenario + ": manipulability per path point", fontsize=10)
    name = save(fig, out, "manipulability_%s.png" % scenario)
    return name, ("Manipulability per path point on %s, without (red) and with (blue) "
                  "optimisation, per solver (the paper's Figs. 3 and 5)." % scenario)


def average_manipulability(runs, scenarios, solvers, out):
    """Figs. 4 and 6: average m per solver as bars, without and with optimisation."""
    fig, axes = panels(len(scenarios), 2, 5.0, 2.8)
    width = 0.4
    for ax, scenario in zip(axes, scenarios):
        for offset, on, colour, label in ((-width / 2, False, OFF_COLOUR, "without opt."),
                                          (width / 2, True, ON_COLOUR, "with opt.")):
            values = [runs[(scenario, s, on)]["avg_manipulability"] if (scenario, s, on) in runs else 0.0
                      for s in solvers]
            ax.bar([i + offset for i in range(len(solvers))], values, width, color=colour, label=label)
        ax.set_xticks(range(len(solvers)))
        ax.set_xticklabels(solvers, fontsize=8)
        ax.set_title(scenario, fontsize=9)
        ax.set_ylabel("average m", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(axis="y", alpha=0.3)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="upper center", ncol=2, fontsize=8)
    name = save(fig, out, "average_manipulability.png", top=0.93)
    return name, ("Average manipulability per solver, without (red) and with (blue) optimisation "
                  "(the paper's Figs. 4 and 6).")


def solve_times(root, runs, scenarios, solvers, out):
    """Fig. 7: per-point solve-time distributions per solver, log scale."""
    fig, axes = panels(len(scenarios), 2, 5.0, 2.8, sharey=True)
    for ax, scenario in zip(axes, scenarios):
        for offset, on, colour in ((-0.2, False, OFF_COLOUR), (0.2, True, ON_COLOUR)):
            data, positions = [], []
            for i, solver in enumerate(solvers):
                run = runs.get((scenario, solver, on))
                if run is None:
                    continue
                points = read_csv(os.path.join(run_dir(root, run), "points.csv"))
                data.append([max(float(p["solve_us"]), 1e-3) for p in points])
                positions.append(i + offset)
            if data:
                ax.boxplot(data, positions=positions, widths=0.35, sym=".", patch_artist=True,
                           boxprops={"facecolor": colour, "alpha": 0.5},
                           medianprops={"color": "black"}, flierprops={"markersize": 2})
        ax.set_yscale("log")
        ax.set_xticks(range(len(solvers)))
        ax.set_xticklabels(solvers, fontsize=8)
        ax.set_xlim(-0.6, len(solvers) - 0.4)
        ax.set_title(scenario, fontsize=9)
        ax.set_ylabel("solve time per point (us)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(axis="y", alpha=0.3)
    name = save(fig, out, "solve_times.png")
    return name, ("Solve time per path point (log scale) per solver, without (red) and with (blue) "
                  "optimisation (the paper's Fig. 7); boxes: quartiles, whiskers: 1.5 IQR.")


def conflict_errors(root, runs, scenario, solvers, out, floor=1e-12):
    """RCM error (mm) and pose error per path point per solver, log scale; columns: off, on."""
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 5.6), squeeze=False, sharex=True, sharey="row")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for column, on in enumerate((False, True)):
        for k, solver in enumerate(solvers):
            run = runs.get((scenario, solver, on))
            if run is None:
                continue
            points = read_csv(os.path.join(run_dir(root, run), "points.csv"))
            index = [int(p["index"]) for p in points]
            colour = colours[k % len(colours)]
            axes[0][column].plot(index, [max(1e3 * float(p["rcm_error_m"]), floor) for p in points],
                                 color=colour, label=solver, linewidth=1.0)
            axes[1][column].plot(index, [max(float(p["pose_error"]), floor) for p in points],
                                 color=colour, label=solver, linewidth=1.0)
        axes[0][column].set_title("%s opt." % ("with" if on else "without"), fontsize=9)
        axes[1][column].set_xlabel("path point", fontsize=8)
    axes[0][0].set_ylabel("RCM error (mm)", fontsize=8)
    axes[1][0].set_ylabel("pose error |log6|", fontsize=8)
    for ax in axes.flat:
        ax.set_yscale("log")
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.suptitle(scenario + ": RCM and pose error per path point", fontsize=10, y=0.99)
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.95),
               ncol=min(len(labels), 7), fontsize=8)
    name = save(fig, out, "conflict_errors_%s.png" % scenario, top=0.89)
    return name, ("RCM error (mm, top) and pose error (bottom) per path point on %s, per solver, "
                  "without (left) and with (right) optimisation, log scale (values below %g "
                  "drawn at %g)." % (scenario, floor, floor))


def clearance_per_point(root, runs, scenario, solvers, out):
    """Clearance (mm) per path point per solver; columns: off, on; zero drawn as the limit."""
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.2), squeeze=False, sharey="row")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for column, on in enumerate((False, True)):
        ax = axes[0][column]
        for k, solver in enumerate(solvers):
            run = runs.get((scenario, solver, on))
            if run is None:
                continue
            points = [p for p in read_csv(os.path.join(run_dir(root, run), "points.csv"))
                      if p["min_clearance_m"] != ""]
            ax.plot([int(p["index"]) for p in points], [1e3 * float(p["min_clearance_m"]) for p in points],
                    color=colours[k % len(colours)], label=solver, linewidth=1.0)
        ax.axhline(0.0, color="black", linewidth=0.8, linestyle="--")
        ax.set_title("%s opt." % ("with" if on else "without"), fontsize=9)
        ax.set_xlabel("path point", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("clearance (mm)", fontsize=8)
    handles, labels = axes[0][0].get_legend_handles_labels()
    if not handles:
        handles, labels = axes[0][1].get_legend_handles_labels()
    fig.suptitle(scenario + ": clearance per path point", fontsize=10, y=0.99)
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.93),
               ncol=max(1, min(len(labels), 7)), fontsize=8)
    name = save(fig, out, "clearance_%s.png" % scenario, top=0.84)
    return name, ("Clearance (distance minus min, mm, the smallest over the distance constraints) per "
                  "path point on %s, per solver, without (left) and with (right) optimisation; below "
                  "the dashed line a constraint is violated." % scenario)


def breathing(root, runs, scenario, solvers, out, floor=1e-9):
    """The trocar's displacement (mm) and the RCM error (mm, log) per path point per solver."""
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 5.0), squeeze=False, sharex=True, sharey="row")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    trocar = None
    for column, on in enumerate((False, True)):
        for k, solver in enumerate(solvers):
            run = runs.get((scenario, solver, on))
            if run is None:
                continue
            points = read_csv(os.path.join(run_dir(root, run), "points.csv"))
            index = [int(p["index"]) for p in points]
            if trocar is None and points and "trocar_x" in points[0]:
                trocar = (index, [[float(p["trocar_" + a]) for p in points] for a in "xyz"])
            axes[1][column].plot(index, [max(1e3 * float(p["rcm_error_m"]), floor) for p in points],
                                 color=colours[k % len(colours)], label=solver, linewidth=1.0)
        axes[1][column].set_xlabel("path point", fontsize=8)
        axes[0][column].set_title("%s opt." % ("with" if on else "without"), fontsize=9)
    if trocar is not None:
        index, columns = trocar
        for column in range(2):
            for axis, values in zip("xyz", columns):
                axes[0][column].plot(index, [1e3 * (v - values[0]) for v in values], label="trocar " + axis,
                                     linewidth=1.0)
        axes[0][0].legend(fontsize=7)
    axes[0][0].set_ylabel("trocar displacement (mm)", fontsize=8)
    axes[1][0].set_ylabel("RCM error (mm)", fontsize=8)
    for ax in axes[1]:
        ax.set_yscale("log")
    for ax in axes.flat:
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    handles, labels = axes[1][0].get_legend_handles_labels()
    if not handles:
        handles, labels = axes[1][1].get_legend_handles_labels()
    fig.suptitle(scenario + ": moving trocar and RCM error per path point", fontsize=10, y=0.99)
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.95),
               ncol=max(1, min(len(labels), 7)), fontsize=8)
    name = save(fig, out, "breathing_%s.png" % scenario, top=0.87)
    return name, ("The trocar's displacement from its position at the first point (mm, top; points.csv "
                  "trocar_x/y/z) and the RCM error measured from each point's trocar (mm, bottom, log "
                  "scale, values below %g drawn at %g) per path point on %s, per solver, without (left) "
                  "and with (right) optimisation." % (floor, floor, scenario))


def xyz(rows, prefix):
    """The x, y and z columns prefix_x, prefix_y, prefix_z of geometry.csv rows."""
    return [[float(r[prefix + "_" + a]) for r in rows] for a in "xyz"]


def path_3d(root, run, out, shafts=10):
    """Figs. 1-2: the target path, the tip, the trocar and the tool shaft at sampled points."""
    rows = read_csv(os.path.join(run_dir(root, run), "geometry.csv"))
    fig = plt.figure(figsize=(4.8, 4.4))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*xyz(rows, "target"), color="tab:blue", linewidth=1.2, label="target path")
    ax.plot(*xyz(rows, "tip"), color="black", linestyle="none", marker=".", markersize=2, label="tip")
    if "pre_x" in rows[0]:
        step = max(1, len(rows) // shafts)
        for k, r in enumerate(rows[::step]):
            ax.plot(*[[float(r["pre_" + a]), float(r["post_" + a])] for a in "xyz"], color="grey",
                    linewidth=1.0, label="tool shaft" if k == 0 else None)
        trocar = [float(rows[0]["trocar_" + a]) for a in "xyz"]
        ax.scatter(*trocar, color="magenta", s=30, label="trocar (RCM)")
    ax.set_xlabel("x (m)", fontsize=7)
    ax.set_ylabel("y (m)", fontsize=7)
    ax.set_zlabel("z (m)", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.legend(fontsize=7, loc="upper left")
    mode = "with" if run["manipulability"] else "without"
    ax.set_title("%s: %s, %s opt." % (run["scenario"], run["solver"], mode), fontsize=9)
    name = save(fig, out, "path_3d_%s.png" % run["scenario"])
    caption = "%s: target path (blue), tip positions (black)" % run["scenario"]
    if "pre_x" in rows[0]:
        every = "every point" if step == 1 else "one point in %d" % step
        caption += ", trocar (magenta) and the tool shaft p_pre-p_post at %s (grey)" % every
    return name, caption + ", solved by %s %s optimisation (the paper's Figs. 1-2)." % (run["solver"], mode)


def main():
    args = sys.argv[1:]
    named = {"--conflict": [], "--obstacle": [], "--breathing": []}
    for option, names in named.items():
        while option in args:
            at = args.index(option)
            if at + 1 >= len(args):
                sys.exit("plot_results.py: %s needs a scenario name" % option)
            names.append(args[at + 1])
            del args[at:at + 2]
    conflicts, obstacles, breathings = named["--conflict"], named["--obstacle"], named["--breathing"]
    if len(args) != 1:
        sys.exit("usage: plot_results.py DIR [--conflict SCENARIO]... [--obstacle SCENARIO]... "
                 "[--breathing SCENARIO]... (an rcmik compare output directory)")
    root = args[0]
    with open(os.path.join(root, "summary.json")) as f:
        summary = json.load(f)
    if not summary["runs"]:  # every run refused (summary.json "refused"): nothing was measured
        sys.exit("plot_results.py: %s has no run (every solver refused every scenario, see its "
                 "results.md): no figures" % os.path.join(root, "summary.json"))
    runs = {(r["scenario"], r["solver"], r["manipulability"]): r for r in summary["runs"]}
    scenarios = ordered(r["scenario"] for r in summary["runs"])
    # The report's solver order (summary.json "solvers"; older files: first seen among the runs),
    # so that a solver keeps its colour in every figure even where it refused a scenario.
    solvers = [s for s in summary.get("solvers", []) if any(r["solver"] == s for r in summary["runs"])]
    solvers = solvers or ordered(r["solver"] for r in summary["runs"])
    out = os.path.join(root, "figures")
    os.makedirs(out, exist_ok=True)
    paper_like = [s for s in scenarios if s not in conflicts + obstacles + breathings]
    figures = [manipulability_per_point(root, runs, s, solvers, out) for s in paper_like]
    if paper_like:
        figures.append(average_manipulability(runs, paper_like, solvers, out))
    figures.append(solve_times(root, runs, scenarios, solvers, out))
    figures += [conflict_errors(root, runs, s, solvers, out) for s in scenarios if s in conflicts]
    figures += [clearance_per_point(root, runs, s, solvers, out) for s in scenarios if s in obstacles]
    figures += [breathing(root, runs, s, solvers, out) for s in scenarios if s in breathings]
    shown = "hqp" if "hqp" in solvers else solvers[0]  # the paper's method where it was run
    for s in scenarios:
        run = runs.get((s, shown, True)) or runs.get((s, shown, False))
        if run is not None:
            figures.append(path_3d(root, run, out))
    with open(os.path.join(out, "figures.json"), "w") as f:
        json.dump([{"file": name, "caption": caption} for name, caption in figures], f, indent=2)
        f.write("\n")
    print("plot_results.py: wrote %d figures to %s" % (len(figures), out))


if __name__ == "__main__":
    main()
