#include "cli/ik_command.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "cli/arguments.h"
#include "cli/exit_codes.h"
#include "cli/json_output.h"
#include "cli/track_command.h"
#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/joint_sampler.h"
#include "rcmik/problems/number.h"
#include "rcmik/problems/path.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/global/global_solvers.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"

namespace rcmik::cli {
namespace {

std::string Trim(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return {};
  const std::size_t end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(Trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

bool ParseNumber(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

void RequirePositive(double value, const std::string& option) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw UsageError(option + ": must be a finite number > 0 (got " + FormatNumber(value) + ")");
  }
}

}  // namespace

double ShaftFractionAt(const Model& model, const std::optional<RcmGeometry>& rcm,
                       const VectorX& q) {
  if (!rcm || !q.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  Data data(model);
  ForwardKinematics(model, data, q);
  RcmState state(model);
  return ComputeRcm(model, data, *rcm, state, /*with_jacobian=*/false)
             ? state.shaft_fraction
             : std::numeric_limits<double>::quiet_NaN();
}

std::string UndefinedShaftAt(const Model& model, const std::optional<RcmGeometry>& rcm,
                             const VectorX& q) {
  if (!rcm || ShaftDefinedAt(model, *rcm, q)) return {};
  return "the shaft frames' origins coincide at this seed: the RCM (the shaft line) is undefined "
         "there";
}

std::vector<VectorX> ReadSeedsCsv(const std::string& file, const Model& model, int targets,
                                  const std::optional<RcmGeometry>& rcm) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open seeds CSV file");
  const int n = model.num_joints();
  std::vector<VectorX> seeds;
  const std::vector<std::string> lines = CsvLines(in, file);
  bool seen_content = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_number = static_cast<int>(i) + 1;
    const std::string content = Trim(lines[i]);
    if (content.empty() || content.front() == '#') continue;
    const std::string where = file + ":" + std::to_string(line_number) + ": ";
    const std::vector<std::string> fields = SplitFields(content);
    if (!seen_content) {
      seen_content = true;
      double unused = 0.0;
      if (std::none_of(fields.begin(), fields.end(),
                       [&](const std::string& f) { return ParseNumber(f, unused); })) {
        continue;  // header
      }
    }
    if (static_cast<int>(fields.size()) != n) {
      throw InputError(where + "expected " + std::to_string(n) +
                       " joint values (one per joint, chain order), got " +
                       std::to_string(fields.size()));
    }
    VectorX q(n);
    for (int j = 0; j < n; ++j) {
      const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
      const std::string column =
          "column " + std::to_string(j + 1) + " (joint " + joint.name + "): ";
      if (!ParseNumber(fields[static_cast<std::size_t>(j)], q[j])) {
        throw InputError(where + column + "expected a number, got '" +
                         fields[static_cast<std::size_t>(j)] + "'");
      }
      if (!std::isfinite(q[j])) {
        throw InputError(where + column + "value is not finite");
      }
      if (const std::string outside = OutsideJointLimits(q[j], joint.lower, joint.upper);
          !outside.empty()) {
        throw InputError(where + column + outside);
      }
    }
    if (const std::string undefined = UndefinedShaftAt(model, rcm, q); !undefined.empty()) {
      throw InputError(where + undefined);
    }
    seeds.push_back(std::move(q));
  }
  if (static_cast<int>(seeds.size()) != targets) {
    throw InputError(file + ": " + std::to_string(seeds.size()) + " seed lines for " +
                     std::to_string(targets) + " targets (one seed per target)");
  }
  return seeds;
}

IkRun RunIk(const IkArguments& args) {
  RequirePositive(args.max_time_ms, "--max-time-ms");
  RequirePositive(args.tolerance, "--tolerance");
  if (!args.trocar && (!args.shaft_from.empty() || !args.shaft_to.empty())) {
    throw UsageError("--shaft-from / --shaft-to need --trocar");
  }
  if (args.trocar && (args.shaft_from.empty() || args.shaft_to.empty())) {
    throw UsageError("--trocar needs --shaft-from and --shaft-to");
  }
  std::optional<Vector3> trocar;
  if (args.trocar) trocar = ParseVector3(*args.trocar, "--trocar");
  std::unique_ptr<IkSolver> solver;
  try {
    solver = CreateSolver(args.solver);
  } catch (const InputError& e) {
    throw UsageError(std::string("--solver: ") + e.what());
  }

  const Model model = Model::FromUrdfFile(args.urdf, args.base, args.tip);
  std::optional<RcmGeometry> rcm;
  if (trocar) rcm = RcmGeometry::FromLinks(model, args.shaft_from, args.shaft_to, *trocar);
  const std::vector<Pose> targets = CsvPath(args.targets);
  const int count = static_cast<int>(targets.size());
  std::vector<VectorX> seeds;
  if (!args.seeds.empty()) seeds = ReadSeedsCsv(args.seeds, model, count, rcm);
  const VectorX nominal = NominalConfiguration(model);
  // As a scenario file's rcm is checked (at its start): shaft links whose
  // origins coincide (a fixed joint without offset) leave eqs. 15-17
  // undefined for every target. Given seeds are checked as they are read.
  if (rcm && seeds.empty() && !ShaftDefinedAt(model, *rcm, nominal)) {
    throw UsageError("--shaft-from '" + args.shaft_from + "' and --shaft-to '" + args.shaft_to +
                     "' have coincident origins at the joint-range midpoints: the shaft line "
                     "is undefined");
  }

  SolverSettings settings;
  settings.max_time_ms = args.max_time_ms;
  settings.max_error = args.tolerance;
  settings.rcm_error_max = args.tolerance;
  settings.manipulability = ParseOnOff(args.manipulability, "--manipulability").value_or(false);
  // The stack: the flags' values read as a scenario file's keys.
  std::optional<Stack> stack;
  try {
    stack = StackFromYaml(args.tasks, args.constraints, {model, args.shaft_from, args.shaft_to},
                          settings, solver->default_layout(), "--tasks", "--constraints");
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
  try {
    solver->Setup(model, rcm, settings, stack);
  } catch (const InputError& e) {
    throw UsageError(std::string("--solver ") + args.solver + ": " + e.what());
  }

  IkRun run;
  run.solver = args.solver;
  run.has_clearance = solver->problem().stack().Has("distance");
  run.tolerance = args.tolerance;
  SolveResult result;
  for (int i = 0; i < count; ++i) {
    const VectorX& seed = seeds.empty() ? nominal : seeds[static_cast<std::size_t>(i)];
    solver->Solve(targets[static_cast<std::size_t>(i)], seed, result);
    IkRecord record;
    record.index = i;
    record.status = result.status;
    record.solve_us = result.solve_time_us;
    record.restarts = LastRestarts(*solver);
    record.pose_error = result.pose_error;
    record.rcm_error_m = result.rcm_error;
    record.manipulability = result.manipulability;
    record.shaft_fraction = ShaftFractionAt(model, rcm, result.q);
    record.min_clearance_m = result.min_clearance;
    record.q = result.q;
    run.records.push_back(std::move(record));
  }

  if (!args.out.empty()) {
    std::error_code error;
    std::filesystem::create_directories(args.out, error);
    const std::string file = args.out + "/results.csv";
    std::ofstream out(file);
    if (!out) throw UsageError("--out: cannot write " + file);
    WriteIkResultsCsv(run, out);
  }
  return run;
}

nlohmann::ordered_json IkSummaryJson(const IkRun& run) {
  nlohmann::ordered_json j;
  const int targets = static_cast<int>(run.records.size());
  int solved = 0;
  nlohmann::ordered_json statuses;
  for (SolveStatus status : kAllSolveStatuses) statuses[std::string(ToString(status))] = 0;
  std::vector<double> times;
  double restarts_sum = 0.0;
  int restarts_max = 0;
  for (const IkRecord& r : run.records) {
    nlohmann::ordered_json& count = statuses[std::string(ToString(r.status))];
    count = count.get<int>() + 1;
    if (MetTolerances(r.status)) ++solved;
    times.push_back(r.solve_us);
    restarts_sum += r.restarts;
    restarts_max = std::max(restarts_max, r.restarts);
  }
  const TimingSummary t = SummariseTimes(times);
  j["solver"] = run.solver;
  j["targets"] = targets;
  j["solved"] = solved;
  j["success_rate"] = targets > 0 ? static_cast<double>(solved) / targets : 0.0;
  j["statuses"] = statuses;
  j["solve_us"] = {{"mean", t.mean}, {"median", t.median}, {"p95", t.p95}, {"max", t.max}};
  j["restarts"] = {{"mean", targets > 0 ? restarts_sum / targets : 0.0}, {"max", restarts_max}};
  if (run.has_clearance) {
    double min_clearance = std::numeric_limits<double>::infinity();
    int violations = 0;
    for (const IkRecord& r : run.records) {
      min_clearance = std::min(min_clearance, r.min_clearance_m);
      violations += r.min_clearance_m < -run.tolerance ? 1 : 0;
    }
    AddClearanceJson(j, min_clearance, violations);
  }
  return j;
}

void WriteIkResultsCsv(const IkRun& run, std::ostream& out) {
  out << "index,status,solve_us,restarts,pose_error,rcm_error_m,manipulability,shaft_fraction,"
         "min_clearance_m";
  const Eigen::Index n = run.records.empty() ? 0 : run.records.front().q.size();
  for (Eigen::Index i = 0; i < n; ++i) out << ",q_" << i + 1;
  out << "\n" << std::setprecision(17);
  for (const IkRecord& r : run.records) {
    out << r.index << ',' << ToString(r.status) << ',' << r.solve_us << ',' << r.restarts << ','
        << r.pose_error << ',' << r.rcm_error_m << ',' << r.manipulability << ',';
    if (std::isfinite(r.shaft_fraction)) out << r.shaft_fraction;  // empty without a trocar
    out << ',';
    if (run.has_clearance) out << r.min_clearance_m;  // empty without a distance task
    for (Eigen::Index i = 0; i < r.q.size(); ++i) out << ',' << r.q[i];
    out << "\n";
  }
}

}  // namespace rcmik::cli
