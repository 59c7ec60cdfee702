#include "cli/track_command.h"

#include <filesystem>
#include <fstream>
#include <ostream>

#include "cli/exit_codes.h"
#include "kinematics/input_error.h"
#include "solvers/registry.h"

namespace rcmik::cli {

nlohmann::ordered_json SummaryJson(const TrackSummary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["solver"] = s.solver;
  j["manipulability"] = s.manipulability;
  j["points"] = s.points;
  j["converged"] = s.converged;
  j["avg_manipulability"] = s.avg_manipulability;
  j["max_manipulability"] = s.max_manipulability;
  j["min_manipulability"] = s.min_manipulability;
  j["avg_rcm_error_m"] = s.avg_rcm_error_m;
  j["max_rcm_error_m"] = s.max_rcm_error_m;
  j["avg_pose_error"] = s.avg_pose_error;
  j["max_pose_error"] = s.max_pose_error;
  j["joint_limit_violations"] = s.joint_limit_violations;
  j["limit_clamps"] = s.limit_clamps;
  j["avg_iterations"] = s.avg_iterations;
  j["solve_us"] = {{"mean", s.solve_us.mean},
                   {"median", s.solve_us.median},
                   {"p95", s.solve_us.p95},
                   {"max", s.solve_us.max}};
  return j;
}

TrackResult RunTrack(const TrackArguments& args) {
  Scenario scenario = LoadScenario(args.scenario);
  if (args.manipulability == "on" || args.manipulability == "off") {
    scenario.solver.manipulability = args.manipulability == "on";
  } else if (!args.manipulability.empty()) {
    throw UsageError("--manipulability: expected 'on' or 'off', got '" + args.manipulability + "'");
  }
  if (args.points < 0) throw UsageError("--points: must be positive");
  const ScenarioInstance instance = InstantiateScenario(scenario, args.points);
  std::unique_ptr<IkSolver> solver;
  try {
    solver = CreateSolver(args.solver);
  } catch (const InputError& e) {
    throw UsageError(std::string("--solver: ") + e.what());
  }
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  TrackResult result = TrackPath(*solver, instance);
  if (!args.out.empty()) {
    std::error_code error;
    std::filesystem::create_directories(args.out, error);
    const std::string file = args.out + "/points.csv";
    std::ofstream csv(file);
    if (!csv) throw UsageError("--out: cannot write " + file);
    WritePointsCsv(result, csv);
  }
  return result;
}

void PrintSolvers(std::ostream& out) {
  for (const std::string& name : SolverNames()) {
    out << name << "\t" << SolverDescription(name) << "\n";
  }
}

}  // namespace rcmik::cli
