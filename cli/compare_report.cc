#include "cli/compare_report.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "rcmik/kinematics/input_error.h"

namespace rcmik::cli {

using Json = nlohmann::ordered_json;

// ---- data/published/paper_tables.yaml ----

namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& key, const std::string& what) {
  throw InputError(file + ": " + key + ": " + what);
}

double Number(const YAML::Node& node, const std::string& file, const std::string& key) {
  try {
    const double value = node.as<double>();
    if (!std::isfinite(value)) Fail(file, key, "expected a finite number");
    return value;
  } catch (const YAML::Exception&) {
    Fail(file, key, "expected a number");
  }
}

std::string Text(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node || !node.IsScalar()) Fail(file, key, "missing or not a string");
  return node.as<std::string>();
}

PublishedRun ReadRun(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node || !node.IsMap()) Fail(file, key, "missing or not a mapping");
  PublishedRun run;
  const struct {
    const char* name;
    std::optional<double> PublishedRun::*value;
  } fields[] = {{"avg_manipulability", &PublishedRun::avg_manipulability},
                {"max_manipulability", &PublishedRun::max_manipulability},
                {"avg_rcm_error_mm", &PublishedRun::avg_rcm_error_mm},
                {"avg_pose_error", &PublishedRun::avg_pose_error}};
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    bool known = false;
    for (const auto& field : fields) {
      if (name != field.name) continue;
      run.*field.value = Number(entry.second, file, key + "." + name);
      known = true;
    }
    if (!known) Fail(file, key + "." + name, "unknown key");
  }
  return run;
}

Matrix3 ReadMatrix(const YAML::Node& rows, const std::string& file, const std::string& key) {
  if (!rows || !rows.IsSequence() || rows.size() != 3) Fail(file, key, "expected 3 rows");
  Matrix3 matrix;
  for (int r = 0; r < 3; ++r) {
    if (!rows[r].IsSequence() || rows[r].size() != 3) Fail(file, key, "expected 3 x 3");
    for (int c = 0; c < 3; ++c) matrix(r, c) = Number(rows[r][c], file, key);
  }
  return matrix;
}

}  // namespace

PublishedTables LoadPublishedTables(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(file + ": published tables file not found");
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": YAML error: " + e.what());
  }
  PublishedTables tables;
  tables.source = Text(root["source"], file, "source");
  tables.timing = Text(root["timing"], file, "timing");
  const YAML::Node rows = root["orientation"];
  tables.orientation = ReadMatrix(rows, file, "orientation");
  if (const YAML::Node names = root["orientation_names"]) {
    if (!names.IsMap()) Fail(file, "orientation_names", "not a mapping");
    for (const auto& entry : names) {
      const std::string name = entry.first.as<std::string>();
      tables.orientation_names[name] = ReadMatrix(entry.second, file, "orientation_names." + name);
    }
  }
  const YAML::Node gains = root["table_I_gains"];
  if (!gains || !gains.IsMap()) Fail(file, "table_I_gains", "missing or not a mapping");
  for (const auto& chain : gains) {
    const std::string key = "table_I_gains." + chain.first.as<std::string>();
    TaskGains& g = tables.table_i_gains[chain.first.as<std::string>()];
    for (const GainField& field : kGainFields) {
      if (!chain.second[field.name]) Fail(file, key + "." + field.name, "missing");
      g.*field.value = Number(chain.second[field.name], file, key + "." + field.name);
    }
  }
  const YAML::Node scenarios = root["scenarios"];
  if (!scenarios || !scenarios.IsMap()) Fail(file, "scenarios", "missing or not a mapping");
  for (const auto& entry : scenarios) {
    const std::string name = entry.first.as<std::string>();
    const std::string key = "scenarios." + name;
    const YAML::Node& node = entry.second;
    PublishedScenario s;
    s.table = Text(node["table"], file, key + ".table");
    if (s.table != "II" && s.table != "III") Fail(file, key + ".table", "expected II or III");
    s.chain = Text(node["chain"], file, key + ".chain");
    s.off = ReadRun(node["off"], file, key + ".off");
    s.on = ReadRun(node["on"], file, key + ".on");
    if (node["avg_manipulability_change_percent"]) {
      s.avg_manipulability_change_percent = Number(node["avg_manipulability_change_percent"], file,
                                                   key + ".avg_manipulability_change_percent");
    }
    if (node["orientation_note"]) {
      s.orientation_note = Text(node["orientation_note"], file, key + ".orientation_note");
    }
    if (node["start_note"]) s.start_note = Text(node["start_note"], file, key + ".start_note");
    tables.scenarios[name] = s;
  }
  return tables;
}

// ---- results.md ----

std::string FormatNumber(std::optional<double> value) {
  if (!value) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", *value);
  return text;
}

namespace {

const Json* FindRun(const Json& summary, const std::string& scenario, const std::string& solver,
                    bool manipulability) {
  for (const Json& run : summary.at("runs")) {
    if (run.at("scenario") == scenario && run.at("solver") == solver &&
        run.at("manipulability") == manipulability) {
      return &run;
    }
  }
  return nullptr;
}

std::string OnOff(bool manipulability) { return manipulability ? "with opt." : "without opt."; }

const PublishedScenario* Published(const ReportInput& input, const std::string& scenario) {
  const auto found = input.published.scenarios.find(scenario);
  return found == input.published.scenarios.end() ? nullptr : &found->second;
}

std::string ScenarioHeading(const ReportInput& input, const std::string& scenario) {
  const PublishedScenario* published = Published(input, scenario);
  return "`" + scenario + "`" + (published ? " (" + published->chain + ")" : "");
}

struct Metric {
  const char* label;
  std::optional<double> (*measured)(const Json& run);
  std::optional<double> PublishedRun::*published;
};

const Metric kAvgManipulability{
    "avg manipulability",
    [](const Json& r) -> std::optional<double> { return r.at("avg_manipulability"); },
    &PublishedRun::avg_manipulability};
const Metric kMaxManipulability{
    "max manipulability",
    [](const Json& r) -> std::optional<double> { return r.at("max_manipulability"); },
    &PublishedRun::max_manipulability};
const Metric kAvgRcmError{"avg RCM error (mm)",
                          [](const Json& r) -> std::optional<double> {
                            return 1e3 * r.at("avg_rcm_error_m").get<double>();
                          },
                          &PublishedRun::avg_rcm_error_mm};
const Metric kAvgPoseError{
    "avg pose error", [](const Json& r) -> std::optional<double> { return r.at("avg_pose_error"); },
    &PublishedRun::avg_pose_error};

// One of the paper's tables: a column per scenario and optimisation setting,
// a row per metric and source (the published row first).
void WritePaperTable(const ReportInput& input, const std::vector<std::string>& scenarios,
                     const std::vector<Metric>& metrics, std::ostream& out) {
  out << "| metric | source |";
  for (const std::string& s : scenarios) {
    for (bool m : {false, true}) out << " " << ScenarioHeading(input, s) << " " << OnOff(m) << " |";
  }
  out << "\n|---|---|";
  for (std::size_t i = 0; i < 2 * scenarios.size(); ++i) out << "---|";
  out << "\n";
  bool any_published = false;
  for (const std::string& s : scenarios) any_published |= Published(input, s) != nullptr;
  for (const Metric& metric : metrics) {
    if (any_published) {
      out << "| " << metric.label << " | " << kPublishedLabel << " |";
      for (const std::string& s : scenarios) {
        const PublishedScenario* published = Published(input, s);
        for (bool m : {false, true}) {
          const PublishedRun* run = published ? (m ? &published->on : &published->off) : nullptr;
          out << " " << FormatNumber(run ? run->*metric.published : std::nullopt) << " |";
        }
      }
      out << "\n";
    }
    for (const std::string& solver : input.solvers) {
      out << "| " << metric.label << " | `" << solver << "` |";
      for (const std::string& s : scenarios) {
        for (bool m : {false, true}) {
          const Json* run = FindRun(input.summary, s, solver, m);
          out << " " << FormatNumber(run ? metric.measured(*run) : std::nullopt) << " |";
        }
      }
      out << "\n";
    }
  }
  out << "\n";
}

std::string FormatPercent(std::optional<double> percent) {
  if (!percent) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%+.1f %%", *percent);
  return text;
}

// 100 (avg m with optimisation / avg m without - 1), from summary.json.
std::optional<double> ManipulabilityChange(const Json& summary, const std::string& scenario,
                                           const std::string& solver) {
  const Json* off = FindRun(summary, scenario, solver, false);
  const Json* on = FindRun(summary, scenario, solver, true);
  if (!off || !on || off->at("avg_manipulability").get<double>() <= 0.0) return std::nullopt;
  return 100.0 *
         (on->at("avg_manipulability").get<double>() / off->at("avg_manipulability").get<double>() -
          1.0);
}

// The scenarios of Tables II/III: neither conflicts nor the task-stack kinds.
bool Apart(const ReportScenario& s) { return s.conflict || s.obstacle || s.moving_trocar; }

std::vector<ReportScenario> PaperLike(const ReportInput& input) {
  std::vector<ReportScenario> scenarios;
  for (const ReportScenario& s : input.scenarios) {
    if (!Apart(s)) scenarios.push_back(s);
  }
  return scenarios;
}

// A refusal message in a Markdown table cell.
std::string Cell(std::string text) {
  for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) {
    text.replace(at, 1, "\\|");
  }
  for (char& c : text) c = c == '\n' ? ' ' : c;
  return text;
}

const Json& Refused(const ReportInput& input) {
  static const Json kNone = Json::array();
  return input.summary.contains("refused") ? input.summary.at("refused") : kNone;
}

// The refusal of (scenario, solver, setting), nullptr if the run was not refused.
const Json* FindRefusal(const ReportInput& input, const std::string& scenario,
                        const std::string& solver, bool manipulability) {
  for (const Json& entry : Refused(input)) {
    if (entry.at("scenario") == scenario && entry.at("solver") == solver &&
        entry.at("manipulability") == manipulability) {
      return &entry;
    }
  }
  return nullptr;
}

std::string RefusalText(const Json& entry) {
  return "refused: " + entry.at("refused").get<std::string>();
}

// Whether any of `scenarios` is one of the paper's (has published values).
bool AnyPublished(const ReportInput& input, const std::vector<ReportScenario>& scenarios) {
  return std::any_of(scenarios.begin(), scenarios.end(),
                     [&](const ReportScenario& s) { return Published(input, s.name) != nullptr; });
}

void WriteChangeTable(const ReportInput& input, std::ostream& out) {
  const std::vector<ReportScenario> scenarios = PaperLike(input);
  out << "| source |";
  for (const ReportScenario& s : scenarios) out << " " << ScenarioHeading(input, s.name) << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < scenarios.size(); ++i) out << "---|";
  out << "\n";
  if (AnyPublished(input, scenarios)) {
    out << "| " << kPublishedLabel << " |";
    for (const ReportScenario& s : scenarios) {
      const PublishedScenario* published = Published(input, s.name);
      out << " "
          << FormatPercent(published ? published->avg_manipulability_change_percent : std::nullopt)
          << " |";
    }
    out << "\n";
  }
  for (const std::string& solver : input.solvers) {
    out << "| `" << solver << "` |";
    for (const ReportScenario& s : scenarios) {
      out << " " << FormatPercent(ManipulabilityChange(input.summary, s.name, solver)) << " |";
    }
    out << "\n";
  }
  out << "\n";
}

int Count(const Json& run, const char* status) { return run.at("statuses").at(status).get<int>(); }

void WriteRunTable(const ReportInput& input, std::ostream& out) {
  out << "| scenario | solver | manip. opt. | converged | fallback | stalled | time_budget | other "
         "failures | median (us) | p95 (us) | max (us) | mean (us) | avg iterations | joint-limit "
         "violations | limit clamps | min manipulability |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Json& run : input.summary.at("runs")) {
    const int points = run.at("points");
    const int converged = run.at("converged");
    const int fallback = Count(run, "fallback");
    const int stalled = Count(run, "stalled");
    const int budget = Count(run, "time_budget");
    const Json& t = run.at("solve_us");
    out << "| `" << run.at("scenario").get<std::string>() << "` | `"
        << run.at("solver").get<std::string>() << "` | "
        << (run.at("manipulability").get<bool>() ? "on" : "off") << " | " << converged << "/"
        << points << " | " << fallback << " | " << stalled << " | " << budget << " | "
        << points - converged - fallback - stalled - budget << " | "
        << FormatNumber(t.at("median").get<double>()) << " | "
        << FormatNumber(t.at("p95").get<double>()) << " | "
        << FormatNumber(t.at("max").get<double>()) << " | "
        << FormatNumber(t.at("mean").get<double>()) << " | "
        << FormatNumber(run.at("avg_iterations").get<double>()) << " | "
        << run.at("joint_limit_violations").get<int>() << " | " << run.at("limit_clamps").get<int>()
        << " | " << FormatNumber(run.at("min_manipulability").get<double>()) << " |\n";
  }
  for (const Json& entry : Refused(input)) {
    out << "| `" << entry.at("scenario").get<std::string>() << "` | `"
        << entry.at("solver").get<std::string>() << "` | "
        << (entry.at("manipulability").get<bool>() ? "on" : "off") << " | "
        << Cell(RefusalText(entry)) << " |";
    for (int column = 0; column < 12; ++column) out << " - |";
    out << "\n";
  }
  out << "\n";
  if (!Refused(input).empty()) {
    out << "refused: the solver cannot take the scenario's tasks or constraints and says so "
           "when set up (IkSolver::CheckStack); the run was not made, so it is neither a "
           "failure nor in the averages.\n\n";
  }
}

std::string StatusList(const Json& run) {
  std::string list;
  for (const auto& [status, count] : run.at("statuses").items()) {
    if (status == "converged" || count.get<int>() == 0) continue;
    list += (list.empty() ? "" : ", ") + status + " " + std::to_string(count.get<int>());
  }
  return list;
}

std::string AllStatuses(const Json& run) {
  std::string list;
  for (const auto& [status, count] : run.at("statuses").items()) {
    if (count.get<int>() == 0) continue;
    list += (list.empty() ? "" : ", ") + status + " " + std::to_string(count.get<int>());
  }
  return list;
}

std::string Millimetres(const Json& run, const char* key) {
  return FormatNumber(1e3 * run.at(key).get<double>());
}

// "`hqp` (off and on), `wqp` (off)": the runs grouped by solver in report order.
std::string RunList(const ReportInput& input, const std::vector<const Json*>& runs) {
  std::string text;
  for (const std::string& solver : input.solvers) {
    std::string settings;
    for (const Json* run : runs) {
      if (run->at("solver") != solver) continue;
      settings += (settings.empty() ? "" : " and ") +
                  std::string(run->at("manipulability").get<bool>() ? "on" : "off");
    }
    if (!settings.empty())
      text += (text.empty() ? "" : ", ") + ("`" + solver + "` (" + settings + ")");
  }
  return text;
}

// "a" or "a-b" for the range of `key` over `runs` (scaled).
std::string Range(const std::vector<const Json*>& runs, const char* key, double scale = 1.0) {
  double low = INFINITY, high = -INFINITY;
  for (const Json* run : runs) {
    if (run->at(key).is_null()) continue;
    low = std::min(low, scale * run->at(key).get<double>());
    high = std::max(high, scale * run->at(key).get<double>());
  }
  if (low > high) return "-";
  const std::string a = FormatNumber(low), b = FormatNumber(high);
  return a == b ? a : a + (low < 0.0 ? " to " : "-") + b;
}

// What the conflict runs show, from their numbers only: which runs kept the RCM
// error within rcm_error_max on every point, and what the others traded.
void WriteConflictFindings(const ReportInput& input, const ReportScenario& scenario,
                           std::ostream& out) {
  std::vector<const Json*> kept, lost;
  int converged = 0, points = 0;
  for (const Json& run : input.summary.at("runs")) {
    if (run.at("scenario") != scenario.name) continue;
    converged += run.at("converged").get<int>();
    points += run.at("points").get<int>();
    (run.at("max_rcm_error_m").get<double>() <= scenario.rcm_error_max ? kept : lost)
        .push_back(&run);
  }
  if (points == 0) return;
  out << "Measured: " << converged << " of " << points << " points converged over these runs. ";
  double kept_best_pose = INFINITY, kept_worst_rcm = 0.0;
  for (const Json* run : kept) {
    kept_best_pose = std::min(kept_best_pose, run->at("avg_pose_error").get<double>());
    kept_worst_rcm = std::max(kept_worst_rcm, run->at("max_rcm_error_m").get<double>());
  }
  if (kept.empty()) {
    out << "No run kept the RCM error within rcm_error_max on every point.";
  } else {
    out << RunList(input, kept)
        << " kept the RCM error within rcm_error_max on every point (at most "
        << FormatNumber(1e3 * kept_worst_rcm) << " mm), at an average pose error of "
        << Range(kept, "avg_pose_error") << ".";
  }
  std::vector<std::string> traded;
  for (const std::string& solver : input.solvers) {
    std::vector<const Json*> runs;
    for (const Json* run : lost) {
      if (run->at("solver") == solver) runs.push_back(run);
    }
    if (runs.empty()) continue;
    bool smaller_pose = !kept.empty();
    for (const Json* run : runs) {
      smaller_pose &= run->at("avg_pose_error").get<double>() < kept_best_pose;
    }
    out << " " << RunList(input, runs) << " did not: RCM error up to "
        << Range(runs, "max_rcm_error_m", 1e3) << " mm (average "
        << Range(runs, "avg_rcm_error_m", 1e3) << " mm), average pose error "
        << Range(runs, "avg_pose_error");
    if (!kept.empty()) {
      out << (smaller_pose ? ", smaller than that of every run that kept the RCM"
                           : ", not smaller than that of every run that kept the RCM");
    }
    out << ".";
    if (smaller_pose) traded.push_back("`" + solver + "`");
  }
  if (!kept.empty() && !traded.empty()) {
    std::string names;
    for (std::size_t i = 0; i < traded.size(); ++i) {
      names += (i == 0 ? "" : i + 1 == traded.size() ? " and " : ", ") + traded[i];
    }
    out << " So the runs that held the trocar paid for it in pose error, and " << names
        << " traded RCM error for a smaller pose error.";
  }
  out << "\n\n";
}

void WriteConflictSection(const ReportInput& input, std::ostream& out) {
  bool any = false;
  for (const ReportScenario& s : input.scenarios) any |= s.conflict;
  if (!any) return;
  out << "## Conflict: strict and weighted priorities\n\n"
         "A conflict scenario asks a pose that the chain cannot reach with the shaft through "
         "the trocar, so its points are not expected to converge (the scenario file says how it "
         "is built); the priority order decides which task gives way. It is not part of Tables "
         "II and III. Statuses: points per status (summary.json `statuses`); RCM errors in mm, "
         "pose errors |log6|.\n\n";
  for (const ReportScenario& s : input.scenarios) {
    if (!s.conflict) continue;
    out << "### `" << s.name << "`\n\n";
    if (!s.description.empty()) out << s.description << ". ";
    out << "rcm_error_max = " << FormatNumber(1e3 * s.rcm_error_max)
        << " mm, max_error = " << FormatNumber(s.max_error) << ".\n\n"
        << "| solver | manip. opt. | points | statuses | avg RCM error (mm) | max RCM error (mm) | "
           "avg pose error | max pose error |\n"
           "|---|---|---|---|---|---|---|---|\n";
    for (const std::string& solver : input.solvers) {
      for (bool m : {false, true}) {
        const Json* run = FindRun(input.summary, s.name, solver, m);
        if (!run) continue;
        out << "| `" << solver << "` | " << (m ? "on" : "off") << " | "
            << run->at("points").get<int>() << " | " << AllStatuses(*run) << " | "
            << Millimetres(*run, "avg_rcm_error_m") << " | " << Millimetres(*run, "max_rcm_error_m")
            << " | " << FormatNumber(run->at("avg_pose_error").get<double>()) << " | "
            << FormatNumber(run->at("max_pose_error").get<double>()) << " |\n";
      }
    }
    out << "\n";
    WriteConflictFindings(input, s, out);
  }
  for (const Figure& figure : input.figures) {
    if (figure.file.find("conflict_errors_") == std::string::npos) continue;
    out << "![" << figure.caption << "](" << figure.file << ")\n\n" << figure.caption << "\n\n";
  }
}

// The figure `figures/<prefix><scenario>.png`, if drawn, with its caption.
void WriteFigure(const ReportInput& input, const std::string& file, std::ostream& out) {
  for (const Figure& figure : input.figures) {
    if (figure.file != "figures/" + file) continue;
    out << "![" << figure.caption << "](" << figure.file << ")\n\n" << figure.caption << "\n\n";
  }
}

bool SectionFigure(const std::string& file) {
  return file.find("conflict_errors_") != std::string::npos ||
         file.find("clearance_") != std::string::npos ||
         file.find("breathing_") != std::string::npos;
}

// The scenario's runs (report order) and its refusals.
std::vector<const Json*> ScenarioRuns(const ReportInput& input, const std::string& scenario) {
  std::vector<const Json*> runs;
  for (const std::string& solver : input.solvers) {
    for (bool m : {false, true}) {
      if (const Json* run = FindRun(input.summary, scenario, solver, m)) runs.push_back(run);
    }
  }
  return runs;
}

std::vector<const Json*> ScenarioRefusals(const ReportInput& input, const std::string& scenario) {
  std::vector<const Json*> refused;
  for (const std::string& solver : input.solvers) {
    for (bool m : {false, true}) {
      if (const Json* entry = FindRefusal(input, scenario, solver, m)) refused.push_back(entry);
    }
  }
  return refused;
}

void WriteRefusedRows(const ReportInput& input, const std::string& scenario, int columns,
                      std::ostream& out) {
  for (const Json* entry : ScenarioRefusals(input, scenario)) {
    out << "| `" << entry->at("solver").get<std::string>() << "` | "
        << (entry->at("manipulability").get<bool>() ? "on" : "off") << " | - | "
        << Cell(RefusalText(*entry)) << " |";
    for (int column = 4; column < columns; ++column) out << " - |";
    out << "\n";
  }
}

void WriteRefusedFinding(const ReportInput& input, const std::string& scenario, std::ostream& out) {
  const std::vector<const Json*> refused = ScenarioRefusals(input, scenario);
  for (const std::string& solver : input.solvers) {
    std::vector<const Json*> runs;
    for (const Json* entry : refused) {
      if (entry->at("solver") == solver) runs.push_back(entry);
    }
    if (runs.empty()) continue;
    out << " " << RunList(input, runs) << " refused the scenario at setup ("
        << runs.front()->at("refused").get<std::string>() << ").";
  }
}

void WriteDistanceSection(const ReportInput& input, std::ostream& out) {
  if (std::none_of(input.scenarios.begin(), input.scenarios.end(),
                   [](const ReportScenario& s) { return s.obstacle; })) {
    return;
  }
  out << "## Distance constraints\n\n"
         "A distance constraint keeps a point or a segment of the robot at least `min` from an "
         "obstacle, a sphere or the free side of a plane (docs/scenarios.md, `constraints`). "
         "Clearance: distance minus min at a point's returned q, the smallest over the "
         "scenario's constraints (points.csv `min_clearance_m`), negative when violated. A "
         "point where a constraint keeps the pose from being reached is not converged, so "
         "unconverged points are expected where the path passes the obstacle (the scenario "
         "file says where). Not part of Tables II and III. min clearance: the smallest over "
         "the run's points, mm (summary.json `min_clearance_m`); points violated: points whose "
         "clearance is below -max_error, the tolerance within which a converged point meets "
         "an inequality (`clearance_violations`); RCM errors in mm, pose errors |log6|.\n\n";
  for (const ReportScenario& s : input.scenarios) {
    if (!s.obstacle) continue;
    out << "### `" << s.name << "`\n\n";
    if (!s.description.empty()) out << s.description << ". ";
    out << "Constraints: ";
    for (std::size_t i = 0; i < s.constraints.size(); ++i) {
      out << (i ? "; " : "") << s.constraints[i];
    }
    out << ". rcm_error_max = " << FormatNumber(1e3 * s.rcm_error_max)
        << " mm, max_error = " << FormatNumber(s.max_error) << ".\n\n"
        << "| solver | manip. opt. | points | statuses | min clearance (mm) | points violated | "
           "max RCM error (mm) | avg pose error |\n"
           "|---|---|---|---|---|---|---|---|\n";
    std::vector<const Json*> kept, violated;
    for (const Json* run : ScenarioRuns(input, s.name)) {
      const Json& clearance = run->at("min_clearance_m");
      out << "| `" << run->at("solver").get<std::string>() << "` | "
          << (run->at("manipulability").get<bool>() ? "on" : "off") << " | "
          << run->at("points").get<int>() << " | " << AllStatuses(*run) << " | "
          << (clearance.is_null() ? std::string("-") : FormatNumber(1e3 * clearance.get<double>()))
          << " | " << run->at("clearance_violations").get<int>() << " | "
          << Millimetres(*run, "max_rcm_error_m") << " | "
          << FormatNumber(run->at("avg_pose_error").get<double>()) << " |\n";
      (run->at("clearance_violations").get<int>() == 0 ? kept : violated).push_back(run);
    }
    WriteRefusedRows(input, s.name, 8, out);
    out << "\nMeasured:";
    if (!kept.empty()) {
      out << " " << RunList(input, kept) << " kept every constraint at every point (min "
          << "clearance " << Range(kept, "min_clearance_m", 1e3) << " mm).";
    }
    if (!violated.empty()) {
      out << " " << RunList(input, violated)
          << " did not: " << Range(violated, "clearance_violations")
          << " points violated, min clearance " << Range(violated, "min_clearance_m", 1e3)
          << " mm.";
    }
    WriteRefusedFinding(input, s.name, out);
    out << "\n\n";
    WriteFigure(input, "clearance_" + s.name + ".png", out);
  }
}

void WriteMovingTrocarSection(const ReportInput& input, std::ostream& out) {
  if (std::none_of(input.scenarios.begin(), input.scenarios.end(),
                   [](const ReportScenario& s) { return s.moving_trocar; })) {
    return;
  }
  out << "## Moving trocar\n\n"
         "The trocar follows `rcm.motion` (docs/scenarios.md), a periodic motion such as "
         "breathing; each point's RCM error is measured from that point's trocar (points.csv "
         "`trocar_x`, `trocar_y`, `trocar_z`). Not part of Tables II and III. RCM errors in mm; "
         "above rcm_error_max: points whose RCM error exceeds it (summary.json "
         "`rcm_violations`).\n\n";
  for (const ReportScenario& s : input.scenarios) {
    if (!s.moving_trocar) continue;
    out << "### `" << s.name << "`\n\n";
    if (!s.description.empty()) out << s.description << ". ";
    out << "Motion: " << s.motion << ". rcm_error_max = " << FormatNumber(1e3 * s.rcm_error_max)
        << " mm, max_error = " << FormatNumber(s.max_error) << ".\n\n"
        << "| solver | manip. opt. | points | statuses | avg RCM error (mm) | max RCM error (mm) | "
           "above rcm_error_max | avg pose error |\n"
           "|---|---|---|---|---|---|---|---|\n";
    std::vector<const Json*> kept, lost;
    for (const Json* run : ScenarioRuns(input, s.name)) {
      out << "| `" << run->at("solver").get<std::string>() << "` | "
          << (run->at("manipulability").get<bool>() ? "on" : "off") << " | "
          << run->at("points").get<int>() << " | " << AllStatuses(*run) << " | "
          << Millimetres(*run, "avg_rcm_error_m") << " | " << Millimetres(*run, "max_rcm_error_m")
          << " | " << run->at("rcm_violations").get<int>() << " | "
          << FormatNumber(run->at("avg_pose_error").get<double>()) << " |\n";
      (run->at("rcm_violations").get<int>() == 0 ? kept : lost).push_back(run);
    }
    WriteRefusedRows(input, s.name, 8, out);
    out << "\nMeasured:";
    if (!kept.empty()) {
      out << " " << RunList(input, kept)
          << " kept the RCM within rcm_error_max of the moving trocar at every point (max "
          << Range(kept, "max_rcm_error_m", 1e3) << " mm).";
    }
    if (!lost.empty()) {
      out << " " << RunList(input, lost) << " did not: " << Range(lost, "rcm_violations")
          << " points above it, max RCM error " << Range(lost, "max_rcm_error_m", 1e3) << " mm.";
    }
    WriteRefusedFinding(input, s.name, out);
    out << "\n\n";
    WriteFigure(input, "breathing_" + s.name + ".png", out);
  }
}

// The gains of rcmik/problems/settings.h that depart from Table I's mapping,
// per chain of the paper's scenarios that ran ("" if none ran).
std::string DefaultGainDepartures(const ReportInput& input) {
  const TaskGains defaults;
  std::string text;
  for (const auto& [chain, table] : input.published.table_i_gains) {
    const bool ran = std::any_of(input.scenarios.begin(), input.scenarios.end(),
                                 [&, &chain = chain](const ReportScenario& s) {
                                   const PublishedScenario* published = Published(input, s.name);
                                   return published != nullptr && published->chain == chain;
                                 });
    if (!ran) continue;
    std::string list;
    for (const GainField& field : kGainFields) {
      if (defaults.*field.value == table.*field.value) continue;
      list += (list.empty() ? "" : ", ") + std::string(field.name) + " = " +
              FormatNumber(defaults.*field.value) +
              " (Table I: " + FormatNumber(table.*field.value) + ")";
    }
    text += (text.empty() ? "" : "; ") + chain + ": " + (list.empty() ? "none" : list);
  }
  return text;
}

void WriteDifferences(const ReportInput& input, std::ostream& out) {
  const std::string departures = DefaultGainDepartures(input);
  out << "## What differs from the paper and why\n\n"
         "### Setup\n\n";
  if (AnyPublished(input, input.scenarios)) {
    out << "- The published values are those of the paper's HQP method, rcmik's `hqp`. The "
           "other solvers are rcmik's and have no published counterpart.\n";
  }
  out << "- The manipulability gradient is exact (analytic); the authors used central "
         "differences with step 1e-3.\n"
         "- Table I's gains are written in rcmik's task-row form (docs/scenarios.md, \"Gain "
         "mapping\": K_t3 = 0.01 * 0.01^2 = 1e-6, KC-2 1e-7, K_r3 = 0.025 / 0.01 = 2.5; "
         "data/published/paper_tables.yaml, table_I_gains); rcmik's manipulability row is "
         "written on log m (the row divided by m), which keeps its meaning but not its scale.\n"
      << "- Gains: a scenario file that sets no gains runs on rcmik's defaults "
         "(rcmik/problems/settings.h; docs/scenarios.md, \"Defaults\")."
      << (departures.empty() ? "" : " They depart from Table I's mapping in " + departures + ".")
      << " A gain that a scenario file sets to another value is listed below with the "
         "scenario.\n"
         "- The differences below are taken from the scenario files.\n";
  std::vector<std::pair<std::string, std::string>> grouped;  // sentence, scenarios
  for (const ReportScenario& s : input.scenarios) {
    for (const std::string& difference : s.differences) {
      auto found = std::find_if(grouped.begin(), grouped.end(),
                                [&](const auto& entry) { return entry.first == difference; });
      if (found == grouped.end()) {
        grouped.push_back({difference, "`" + s.name + "`"});
      } else {
        found->second += ", `" + s.name + "`";
      }
    }
  }
  for (const auto& [difference, scenarios] : grouped) {
    out << "- " << scenarios << ": " << difference << "\n";
  }
  out << "\n### Measured here\n\n";
  bool any = false;
  std::string conflicts, obstacles;
  for (const ReportScenario& s : input.scenarios) {
    if (s.conflict) conflicts += (conflicts.empty() ? "`" : ", `") + s.name + "`";
    if (s.obstacle && !s.conflict) obstacles += (obstacles.empty() ? "`" : ", `") + s.name + "`";
  }
  if (!conflicts.empty()) {
    out << "- " << conflicts
        << ": a conflict scenario, its points are not expected to converge; see \"Conflict: "
           "strict and weighted priorities\".\n";
  }
  if (!obstacles.empty()) {
    out << "- " << obstacles
        << ": distance constraints, points where a constraint keeps the pose from being "
           "reached are not expected to converge; see \"Distance constraints\".\n";
  }
  if (!Refused(input).empty()) {
    out << "- Refused at setup (not run, not failures): ";
    std::vector<std::string> seen;
    for (const Json& entry : Refused(input)) {
      const std::string pair = "`" + entry.at("solver").get<std::string>() + "` on `" +
                               entry.at("scenario").get<std::string>() + "`";
      if (std::find(seen.begin(), seen.end(), pair) != seen.end()) continue;
      out << (seen.empty() ? "" : ", ") << pair;
      seen.push_back(pair);
    }
    out << ".\n";
  }
  for (const Json& run : input.summary.at("runs")) {
    const int points = run.at("points");
    const int converged = run.at("converged");
    const std::string scenario = run.at("scenario");
    if (converged == points ||
        std::any_of(input.scenarios.begin(), input.scenarios.end(), [&](const ReportScenario& s) {
          return (s.conflict || s.obstacle) && s.name == scenario;
        })) {
      continue;
    }
    any = true;
    out << "- `" << run.at("solver").get<std::string>() << "` on `"
        << run.at("scenario").get<std::string>() << "`, optimisation "
        << (run.at("manipulability").get<bool>() ? "on" : "off") << ": " << converged << " of "
        << points << " points converged (" << StatusList(run)
        << "); first unconverged point: " << run.at("first_unconverged").get<int>() << ".\n";
  }
  if (!any) {
    out << (conflicts.empty() && obstacles.empty()
                ? "- Every point of every run converged.\n"
                : "- Every point of every other run converged.\n");
  }
  out << "\nAn unconverged point still counts in the averages above with the q the solver "
         "returned; the next point is seeded with the last converged or fallback q (both meet "
         "the tolerances; a scenario's `seeding: predicted` moves that q by the path's "
         "predicted motion, `seeding: common` seeds every point with the start instead: "
         "docs/scenarios.md).\n\n";
  // The points the clock decided (clock_cut_points: ended at the time
  // budget, or a stage of them cut short by it).
  std::string load_dependent;
  for (const Json& run : input.summary.at("runs")) {
    const int clock = std::max(run.value("clock_cut_points", 0), Count(run, "time_budget"));
    if (clock == 0) continue;
    load_dependent += (load_dependent.empty() ? "" : ", ") + std::string("`") +
                      run.at("solver").get<std::string>() + "` on `" +
                      run.at("scenario").get<std::string>() + "` (" +
                      (run.at("manipulability").get<bool>() ? "on" : "off") + ", " +
                      std::to_string(clock) + ")";
  }
  if (load_dependent.empty()) {
    out << "The clock (max_time_ms) decided no point: none ended at its time budget, and "
           "no stage of one was cut short by it, so every number above except the solve "
           "times is reproducible run to run.\n\n";
  } else {
    out << "Runs with points the clock (max_time_ms) decided, with the count (ended at the "
           "time budget, or a stage cut short by it: the optimisation phase stopped at half "
           "of the budget, a retry skipped, a race): "
        << load_dependent
        << ". Where such a point stops depends on the machine and its load, so these runs' "
           "numbers (not only their times) can change from run to run.\n\n";
  }
  const Json& machine = input.summary.at("machine");
  out << "Timing: the paper reports a " << input.published.timing
      << ". The times here were measured on " << machine.at("cpu").get<std::string>() << " ("
      << machine.at("cores").get<unsigned>() << " cores, shared), one run at a time.\n\n";
}

}  // namespace

void WriteResultsMarkdown(const ReportInput& input, std::ostream& out) {
  const Json& machine = input.summary.at("machine");
  out << "# rcmik compare: results\n\n"
      << "Produced by `" << input.command << "` on " << machine.at("host").get<std::string>()
      << " (" << machine.at("cpu").get<std::string>() << ", " << machine.at("cores").get<unsigned>()
      << " cores, " << machine.at("os").get<std::string>() << "; "
      << machine.at("compiler").get<std::string>() << ", "
      << machine.at("build_type").get<std::string>()
      << "). The machine, build and library versions are in `summary.json`; every run's "
         "points are in `<scenario>/<solver>_<on|off>/points.csv`.\n\n"
      << "Every number below was measured by that command";
  if (AnyPublished(input, input.scenarios)) {
    out << ", except those labelled \"" << kPublishedLabel << "\" (" << input.published.source
        << ", from data/published/paper_tables.yaml)";
  }
  out << ". \"with opt.\" / \"without opt.\": manipulability optimisation on / off.\n\n";
  const std::vector<ReportScenario> paper_like = PaperLike(input);
  std::vector<std::string> with_rcm, without_rcm;
  for (const ReportScenario& s : paper_like) (s.rcm ? with_rcm : without_rcm).push_back(s.name);
  if (!with_rcm.empty()) {
    out << "## Table II: with the RCM\n\n";
    WritePaperTable(input, with_rcm,
                    {kAvgManipulability, kMaxManipulability, kAvgRcmError, kAvgPoseError}, out);
  }
  if (!without_rcm.empty()) {
    out << "## Table III: without the RCM\n\n";
    WritePaperTable(input, without_rcm, {kAvgManipulability, kMaxManipulability, kAvgPoseError},
                    out);
  }
  if (!paper_like.empty()) {
    out << "## Change of average manipulability with optimisation\n\n"
           "100 (avg m with opt. / avg m without - 1)"
        << (AnyPublished(input, paper_like)
                ? "; the published row is the percentage the paper's text states"
                : "")
        << ".\n\n";
    WriteChangeTable(input, out);
  }
  out << "## Per-point solve time, iterations and failures\n\n"
         "Solve time per path point in microseconds (wall clock of one Solve). The status of "
         "each point (summary.json counts the points per status in `statuses`):\n\n"
         "- converged: the solver itself converged; pose error < max_error and RCM error < "
         "rcm_error_max, checked by forward kinematics.\n"
         "- fallback: an NLP backend's own solve did not converge, and the point its "
         "restoration phase reached (Levenberg-Marquardt on the pose and RCM residuals alone) "
         "is returned, or a time or iteration budget ran out at a point within the "
         "tolerances: within the tolerances (checked likewise), but the objective "
         "(manipulability, or the distance to the seed) was not optimised.\n"
         "- stalled: the solve stopped making progress short of the tolerances (e.g. a pose "
         "the RCM does not allow).\n"
         "- time_budget: the point ran out of max_time_ms (load-dependent) short of the "
         "tolerances.\n"
         "- max_iterations: the iteration budget was spent, likewise.\n"
         "- infeasible: a step QP was proven infeasible, or an NLP backend ended at a local "
         "minimum of its constraint violation (an unreachable target, or one reachable only "
         "from another start).\n"
         "- numerical_error: non-finite values, an undefined RCM, a solver breakdown, or a "
         "claimed convergence (or fallback) that forward kinematics does not confirm.\n\n"
         "other failures: max_iterations, infeasible and numerical_error. Joint-limit "
         "violations: points whose solver returned a q outside the joint limits (by more than "
         "1e-9) before Solve clamped it back; limit clamps: iteration steps clamped back to "
         "the limits.\n\n";
  WriteRunTable(input, out);
  WriteConflictSection(input, out);
  WriteDistanceSection(input, out);
  WriteMovingTrocarSection(input, out);
  WriteDifferences(input, out);
  out << "## Figures\n\n";
  if (!input.figures_not_drawn.empty()) {
    out << "Figures were not drawn: " << input.figures_not_drawn << "\n";
    return;
  }
  for (const Figure& figure : input.figures) {
    if (SectionFigure(figure.file)) continue;  // in its section
    out << "![" << figure.caption << "](" << figure.file << ")\n\n" << figure.caption << "\n\n";
  }
}

}  // namespace rcmik::cli
