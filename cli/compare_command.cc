#include "cli/compare_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>

#include "cli/build_info.h"
#include "cli/build_info_config.h"
#include "cli/compare_report.h"
#include "cli/exit_codes.h"
#include "cli/track_command.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"

namespace rcmik::cli {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : separator) + item;
  return text;
}

}  // namespace

void CheckSolverList(const std::vector<std::string>& requested, const std::string& where) {
  std::set<std::string> seen;
  for (const std::string& name : requested) {
    // CreateSolver knows every name, composed ones too (restart:<base>,
    // race:<a>+<b>), and says what is registered.
    try {
      CreateSolver(name);
    } catch (const InputError& e) {
      throw UsageError(where + ": " + e.what());
    }
    if (!seen.insert(name).second) throw UsageError(where + ": '" + name + "' given twice");
  }
}

namespace {

std::vector<std::string> CheckedSolvers(const std::vector<std::string>& requested) {
  if (requested.empty()) return BackendSolverNames();
  CheckSolverList(requested, "--solvers");
  return requested;
}

std::string Scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

// The command line that reproduces a run (for results.md).
std::string CommandLine(const CompareArguments& args) {
  std::string command = "rcmik compare";
  if (!args.scenarios.empty()) command += " --scenarios " + Join(args.scenarios, " ");
  if (!args.solvers.empty()) command += " --solvers " + Join(args.solvers, " ");
  if (args.points) command += " --points " + std::to_string(*args.points);
  if (args.max_time_ms) command += " --max-time-ms " + Scientific(*args.max_time_ms);
  command += " --out " + args.out;
  if (!args.figures) command += " --no-figures";
  return command;
}

std::string MatrixText(const Matrix3& R) {
  std::string text = "[";
  for (int r = 0; r < 3; ++r) {
    text += r ? ", [" : "[";
    for (int c = 0; c < 3; ++c) text += (c ? ", " : "") + Scientific(R(r, c));
    text += "]";
  }
  return text + "]";
}

// The name of a rotation among the paper's (R_up, R_down), "" if none.
std::string OrientationName(const Matrix3& R, const PublishedTables& published) {
  for (const auto& [name, named] : published.orientation_names) {
    if (R.isApprox(named, 1e-9)) return name;
  }
  return "";
}

std::string OrientationText(const Matrix3& R, const PublishedTables& published) {
  const std::string name = OrientationName(R, published);
  return (name.empty() ? "" : name + " = ") + MatrixText(R);
}

// How a scenario file departs from what the paper states: for the paper's
// scenarios (those of paper_tables.yaml) the target orientation, with the
// reason the tables file gives (orientation_note); for every scenario the
// start and any gain the file sets to a value other than rcmik's default
// (rcmik/problems/settings.h), with Table I's value for the chain where known. The
// defaults' own departures from Table I are stated once by the report.
std::vector<std::string> Differences(const ScenarioInstance& instance,
                                     const PublishedTables& published) {
  std::vector<std::string> differences;
  const Scenario& scenario = instance.scenario;
  const auto found = published.scenarios.find(scenario.name);
  const PublishedScenario* paper = found == published.scenarios.end() ? nullptr : &found->second;
  if (paper && scenario.path.type != PathType::kCsv &&
      !scenario.path.orientation.isApprox(published.orientation, 1e-9)) {
    std::string line = "target orientation " +
                       OrientationText(scenario.path.orientation, published) +
                       " (rows) instead of the paper's stated R_d = " +
                       OrientationText(published.orientation, published);
    if (!paper->orientation_note.empty()) line += ": " + paper->orientation_note;
    differences.push_back(line + ".");
  }
  if (scenario.start == StartMode::kFirstPoint) {
    // The reason only where the tables file gives one (start_note): it was
    // measured for that file.
    std::string line =
        "every solver starts from one common solve of the first path point from q0 "
        "(`start: first_point`, by rcmik's Levenberg-Marquardt IK, not timed)";
    if (paper) line += ", not from q0 as in the paper";
    if (paper && !paper->start_note.empty()) line += ": " + paper->start_note;
    differences.push_back(line + ".");
  }
  const TaskGains defaults;
  const auto table =
      paper ? published.table_i_gains.find(paper->chain) : published.table_i_gains.end();
  std::string set;
  for (const GainField& field : kGainFields) {
    const double value = scenario.solver.gains.*field.value;
    if (value == defaults.*field.value) continue;
    set += (set.empty() ? "" : ", ") + std::string(field.name) + " = " + Scientific(value) +
           " (default: " + Scientific(defaults.*field.value);
    if (table != published.table_i_gains.end()) {
      set += ", Table I: " + Scientific(table->second.*field.value);
    }
    set += ")";
  }
  if (!set.empty()) {
    differences.push_back("the scenario file sets " + set +
                          " (see its comments; docs/scenarios.md, \"Defaults\").");
  }
  return differences;
}

std::string VectorText(const Vector3& v) {
  return "[" + Scientific(v.x()) + ", " + Scientific(v.y()) + ", " + Scientific(v.z()) + "]";
}

// A distance constraint in words: "`link_ee` keeps 0 m from the half-space
// below the plane through [0, 0, 0.279] with normal [0, 0, 1]".
std::string ConstraintText(const TaskSpec& spec) {
  if (spec.type != "distance") return "`" + spec.type + "`";
  std::string text = spec.segment_end.empty()
                         ? "`" + spec.frame + "`"
                         : "the segment [`" + spec.frame + "`, `" + spec.segment_end + "`]";
  text += " keeps " + Scientific(spec.min) + " m from ";
  if (spec.sphere) {
    text += "the sphere of radius " + Scientific(spec.sphere->radius) + " m at " +
            VectorText(spec.sphere->center_B);
  } else if (spec.plane) {
    text += "the plane through " + VectorText(spec.plane->point_B) +
            " (free side along its normal " + VectorText(spec.plane->normal_B) + ")";
  }
  return text;
}

bool IsDistance(const TaskSpec& spec) { return spec.type == "distance"; }

// The scenario's distance constraints and distance tasks, in words.
std::vector<std::string> Constraints(const Scenario& scenario) {
  std::vector<std::string> constraints;
  for (const TaskSpec& spec : scenario.constraints) constraints.push_back(ConstraintText(spec));
  for (const std::vector<TaskSpec>& level : scenario.tasks) {
    for (const TaskSpec& spec : level) {
      if (IsDistance(spec)) constraints.push_back(ConstraintText(spec) + " (a task)");
    }
  }
  return constraints;
}

void AddRcmViolations(const TrackResult& result, double rcm_error_max, Json& run) {
  int violations = 0;
  for (const PointRecord& p : result.points) violations += p.rcm_error_m > rcm_error_max ? 1 : 0;
  run["rcm_violations"] = violations;
}

// Runs the figure script on `out`; fills the figures or the reason there are none.
void DrawFigures(const CompareArguments& args, ReportInput& report, std::ostream& progress) {
  if (args.figures && report.summary["runs"].empty()) {
    report.figures_not_drawn = "every run was refused: nothing was measured.";
    progress << "rcmik compare: no figures: " << report.figures_not_drawn << "\n";
    return;
  }
  std::vector<std::string> arguments;
  for (const ReportScenario& s : report.scenarios) {
    if (s.conflict) arguments.insert(arguments.end(), {"--conflict", s.name});
    if (s.obstacle) arguments.insert(arguments.end(), {"--obstacle", s.name});
    if (s.moving_trocar) arguments.insert(arguments.end(), {"--breathing", s.name});
  }
  DrawnFigures drawn = cli::DrawFigures(
      {args.python, args.plot_script, "RCMIK_PLOT_SCRIPT", RCMIK_DEFAULT_PLOT_SCRIPT}, args.figures,
      args.out, arguments, "compare", progress);
  report.figures = std::move(drawn.figures);
  report.figures_not_drawn = std::move(drawn.not_drawn);
}

}  // namespace

std::string DataDir() { return EnvOr("RCMIK_DATA_DIR", RCMIK_DEFAULT_DATA_DIR); }

std::vector<std::string> ConflictScenarioNames() { return {"kc1_conflict_rcm"}; }

bool IsConflictScenario(const std::string& name) {
  static const std::string kRcm = "_rcm", kConflict = "_conflict";
  std::string stem = name;
  if (stem.size() > kRcm.size() &&
      stem.compare(stem.size() - kRcm.size(), kRcm.size(), kRcm) == 0) {
    stem.resize(stem.size() - kRcm.size());
  }
  return stem.size() > kConflict.size() &&
         stem.compare(stem.size() - kConflict.size(), kConflict.size(), kConflict) == 0;
}

std::vector<std::string> StackScenarioNames() {
  return {"kc2_helix_tissue_plane", "kc1_helix_sphere", "kc2_helix_breathing"};
}

std::vector<std::string> DefaultScenarios() {
  std::vector<std::string> names = {"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous",
                                    "kc2_lissajous"};
  for (const std::string& name : ConflictScenarioNames()) names.push_back(name);
  for (const std::string& name : StackScenarioNames()) names.push_back(name);
  std::vector<std::string> files;
  for (const std::string& name : names) files.push_back(DataDir() + "/scenarios/" + name + ".yaml");
  return files;
}

Json RunCompare(const CompareArguments& args, std::ostream& progress) {
  // Every argument is checked before the first run.
  ReportInput report;
  report.solvers = CheckedSolvers(args.solvers);
  if (args.points && (*args.points < 1 || *args.points > kMaxPathPoints)) {
    throw UsageError("--points: must be between 1 and " + std::to_string(kMaxPathPoints) +
                     " (got " + std::to_string(*args.points) + ")");
  }
  if (args.max_time_ms && !(std::isfinite(*args.max_time_ms) && *args.max_time_ms > 0.0)) {
    throw UsageError("--max-time-ms: must be finite and > 0 (got " + Scientific(*args.max_time_ms) +
                     ")");
  }
  if (args.out.empty()) throw UsageError("--out: must not be empty");
  report.published = LoadPublishedTables(DataDir() + "/published/paper_tables.yaml");
  std::vector<ScenarioInstance> instances;
  std::vector<VectorX> starts;  // each scenario's start, found once for all its runs
  std::set<std::string> names;
  for (const std::string& file : args.scenarios.empty() ? DefaultScenarios() : args.scenarios) {
    // The name (the file's stem) is a column of results.md's tables and a
    // code span there: a '|' split the table's columns, a '`' broke the
    // span (a helper's sweep).
    if (const std::string name = std::filesystem::path(file).stem().string();
        name.find_first_of("|`") != std::string::npos) {
      throw UsageError(
          "--scenarios: the scenario name '" + name + "' (" + file +
          ") holds '|' or '`', which results.md's tables cannot show: rename the file");
    }
    instances.push_back(LoadTrackScenario(file, args.points));
    if (args.max_time_ms) instances.back().scenario.solver.max_time_ms = *args.max_time_ms;
    const ScenarioInstance& instance = instances.back();
    // A start that cannot be found (start: first_point or auto) fails here,
    // before any run, not after the scenarios before it have run.
    starts.push_back(StartConfiguration(instance));
    if (!names.insert(instance.scenario.name).second) {
      throw UsageError("--scenarios: two scenarios named '" + instance.scenario.name + "'");
    }
    ReportScenario entry;
    entry.name = instance.scenario.name;
    entry.description = instance.scenario.description;
    entry.rcm = instance.rcm.has_value();
    entry.conflict = IsConflictScenario(entry.name);
    entry.constraints = Constraints(instance.scenario);
    entry.obstacle = !entry.constraints.empty();
    if (instance.scenario.rcm && instance.scenario.rcm->motion) {
      const TrocarMotion& motion = *instance.scenario.rcm->motion;
      entry.moving_trocar = true;
      entry.motion = "trocar " + VectorText(instance.scenario.rcm->trocar) + " m + " +
                     VectorText(motion.amplitude) + " m sin(2 pi i / " + Scientific(motion.period) +
                     ") at path point i";
    }
    entry.rcm_error_max = instance.scenario.solver.rcm_error_max;
    entry.max_error = instance.scenario.solver.max_error;
    entry.differences = Differences(instance, report.published);
    report.scenarios.push_back(entry);
  }
  std::error_code error;
  fs::create_directories(args.out, error);
  if (error) throw UsageError("--out: cannot create " + args.out + ": " + error.message());

  Json runs = Json::array(), refused = Json::array();
  const std::size_t total = 2 * instances.size() * report.solvers.size();
  std::size_t done = 0;
  for (std::size_t k = 0; k < instances.size(); ++k) {
    const ScenarioInstance& instance = instances[k];
    const ReportScenario& entry = report.scenarios[k];
    for (const std::string& solver : report.solvers) {
      for (bool manipulability : {false, true}) {
        const std::string name = instance.scenario.name;
        const std::string head = "[" + std::to_string(++done) + "/" + std::to_string(total) + "] " +
                                 name + " " + solver + " manip=" + (manipulability ? "on" : "off") +
                                 ": ";
        if (const std::string why = SetupRefusal(instance, solver, manipulability); !why.empty()) {
          refused.push_back({{"scenario", name},
                             {"solver", solver},
                             {"manipulability", manipulability},
                             {"refused", why}});
          progress << head << "refused: " << why << "\n" << std::flush;
          continue;
        }
        const std::string dir =
            args.out + "/" + name + "/" + solver + (manipulability ? "_on" : "_off");
        const auto start = std::chrono::steady_clock::now();
        const TrackResult result =
            RunTrackScenario(instance, solver, manipulability, dir, &starts[k]);
        const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
        Json run = SummaryJson(result);
        if (entry.moving_trocar) AddRcmViolations(result, entry.rcm_error_max, run);
        runs.push_back(run);
        char line[64];
        std::snprintf(line, sizeof(line), "%.3f s", elapsed.count());
        progress << head << result.summary.converged << "/" << result.summary.points
                 << " converged, " << result.summary.fallback << " fallback, " << line << "\n"
                 << std::flush;
      }
    }
  }
  report.summary = {{"machine", MachineJson()},
                    {"solvers", report.solvers},
                    {"runs", runs},
                    {"refused", refused}};
  {
    std::ofstream out(args.out + "/summary.json");
    if (!out) throw UsageError("--out: cannot write " + args.out + "/summary.json");
    out << report.summary.dump(2) << "\n";
  }
  DrawFigures(args, report, progress);
  report.command = CommandLine(args);
  std::ofstream markdown(args.out + "/results.md");
  if (!markdown) throw UsageError("--out: cannot write " + args.out + "/results.md");
  WriteResultsMarkdown(report, markdown);
  progress << "rcmik compare: wrote " << args.out << "/results.md and " << args.out
           << "/summary.json\n";
  return report.summary;
}

}  // namespace rcmik::cli
