// `rcmik compare`: every solver on the same scenarios, manipulability
// optimisation off and on, with the paper's published values beside the
// measured ones. Each run is `rcmik track`'s code path (RunTrackScenario).
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace rcmik::cli {

// Throws UsageError "<where>: ..." for a name that is no solver (composed
// names, restart:<base> and race:<a>+<b>, included) or one given twice.
void CheckSolverList(const std::vector<std::string>& requested, const std::string& where);

struct CompareArguments {
  std::vector<std::string> scenarios;  // scenario files; empty: DefaultScenarios()
  std::vector<std::string> solvers;    // solver names (CheckSolverList); empty: the backends
  std::optional<int> points;           // overrides every scenario's N; must be >= 1
  // Overrides every scenario's solver.max_time_ms (ms per path point, > 0):
  // e.g. 1e4 so that iteration budgets decide on a slow or loaded machine.
  std::optional<double> max_time_ms;
  std::string out = "results";  // output directory
  bool figures = true;          // run the figure script
  std::string python;           // "": $RCMIK_PYTHON, else /usr/bin/python3
  std::string plot_script;      // "": $RCMIK_PLOT_SCRIPT, else the source tree's
};

// The directory of the paper's scenarios and the published tables:
// $RCMIK_DATA_DIR if set, else the source tree's data/ (fixed at configure time).
std::string DataDir();

// The pose/RCM conflict scenarios of the default set: {"kc1_conflict_rcm"}.
std::vector<std::string> ConflictScenarioNames();

// Whether a scenario is reported as a pose/RCM conflict, apart from Tables
// II/III (results.md "Conflict: strict and weighted priorities", and its
// figure): its name is <chain>_conflict or <chain>_conflict_rcm, the path
// part `conflict` (as tools/robustness_report.py reads the names).
bool IsConflictScenario(const std::string& name);

// The task-stack scenarios of issue 12 by name: {"kc2_helix_tissue_plane",
// "kc1_helix_sphere", "kc2_helix_breathing"}. Like every scenario with
// distance constraints or a moving trocar they are reported apart from
// Tables II/III (results.md "Distance constraints", "Moving trocar").
std::vector<std::string> StackScenarioNames();

// DataDir()/scenarios/<name>.yaml for the paper's four scenarios
// (kc1_helix_rcm, kc2_helix_rcm, kc1_lissajous, kc2_lissajous), then
// ConflictScenarioNames(), then StackScenarioNames().
std::vector<std::string> DefaultScenarios();

// Runs every (scenario, solver, off/on) in that order, with one progress line
// per run on `progress`, and writes into args.out:
//   <scenario>/<solver>_<off|on>/points.csv and geometry.csv (as rcmik track),
//   summary.json ({"machine": MachineJson(), "solvers": [the solvers, in
//   order], "runs": [SummaryJson of each run, with a distance task's "min_clearance_m" and
//   "clearance_violations" (TrackSummary)], "refused": [...]}); a run of a scenario with a
//   moving trocar also has
//   "rcm_violations" (points whose RCM error exceeds rcm_error_max). A solver that refuses the
//   scenario at Setup (an InputError from SetupForScenario, e.g. nsp and inequalities) is not run:
//   "refused" gets {"scenario", "solver", "manipulability", "refused":
//   "<message>"} and results.md lists it as "refused: <message>"; figures/*.png
//   (tools/plot_results.py; a warning on `progress` if it cannot run), results.md.
// Validates every argument before the first run: UsageError for an unknown or
// repeated solver, a repeated scenario name or --points < 1; InputError for a
// missing or bad scenario file or published tables file. Returns summary.json.
nlohmann::ordered_json RunCompare(const CompareArguments& args, std::ostream& progress);

}  // namespace rcmik::cli
