#include "cli/track_command.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>

#include "cli/exit_codes.h"
#include "cli/json_output.h"
#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"

namespace rcmik::cli {

nlohmann::ordered_json SummaryJson(const TrackResult& result) {
  const TrackSummary& s = result.summary;
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["solver"] = s.solver;
  j["manipulability"] = s.manipulability;
  j["points"] = s.points;
  j["converged"] = s.converged;
  j["fallback"] = s.fallback;
  nlohmann::ordered_json statuses;
  for (SolveStatus status : kAllSolveStatuses) {
    statuses[std::string(ToString(status))] = 0;
  }
  int first_unconverged = -1;
  for (const PointRecord& p : result.points) {
    nlohmann::ordered_json& count = statuses[std::string(ToString(p.status))];
    count = count.get<int>() + 1;
    if (p.status != SolveStatus::kConverged && first_unconverged < 0) first_unconverged = p.index;
  }
  j["statuses"] = statuses;
  j["first_unconverged"] = first_unconverged;
  j["avg_manipulability"] = s.avg_manipulability;
  j["max_manipulability"] = s.max_manipulability;
  j["min_manipulability"] = s.min_manipulability;
  j["avg_rcm_error_m"] = s.avg_rcm_error_m;
  j["max_rcm_error_m"] = s.max_rcm_error_m;
  j["rcm_undefined_points"] = s.rcm_undefined_points;
  j["rcm_beyond_shaft_points"] = s.rcm_beyond_shaft_points;
  j["max_joint_step"] = s.max_joint_step;
  j["max_joint_step_point"] = s.max_joint_step_point;
  j["earlier_seed_points"] = s.earlier_seed_points;
  if (s.has_clearance) AddClearanceJson(j, s.min_clearance_m, s.clearance_violations);
  j["avg_pose_error"] = s.avg_pose_error;
  j["max_pose_error"] = s.max_pose_error;
  j["joint_limit_violations"] = s.joint_limit_violations;
  j["limit_clamps"] = s.limit_clamps;
  j["clock_cut_points"] = s.clock_cut_points;
  j["avg_iterations"] = s.avg_iterations;
  j["solve_us"] = {{"mean", s.solve_us.mean},
                   {"median", s.solve_us.median},
                   {"p95", s.solve_us.p95},
                   {"max", s.solve_us.max}};
  return j;
}

ScenarioInstance LoadTrackScenario(const std::string& file, std::optional<int> points) {
  if (points && (*points < 1 || *points > kMaxPathPoints)) {
    throw UsageError("--points: must be between 1 and " + std::to_string(kMaxPathPoints) +
                     " (got " + std::to_string(*points) + ")");
  }
  return InstantiateScenario(LoadScenario(file), points.value_or(0));
}

std::optional<bool> ParseOnOff(const std::string& text, const std::string& option) {
  if (text.empty()) return std::nullopt;
  if (text == "on" || text == "off") return text == "on";
  throw UsageError(option + ": expected 'on' or 'off', got '" + text + "'");
}

namespace {

std::ofstream OpenForWriting(const std::string& dir, const std::string& name) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  const std::string file = dir + "/" + name;
  std::ofstream out(file);
  if (!out) throw UsageError("--out: cannot write " + file);
  return out;
}

void WriteXyz(std::ostream& out, const Vector3& p) {
  out << ',' << p.x() << ',' << p.y() << ',' << p.z();
}

}  // namespace

void WriteGeometryCsv(const ScenarioInstance& instance, const TrackResult& result,
                      std::ostream& out) {
  const Model& model = instance.model;
  const std::optional<RcmGeometry>& rcm = instance.rcm;
  out << "index,target_x,target_y,target_z,tip_x,tip_y,tip_z";
  if (rcm) {
    out << ",pre_x,pre_y,pre_z,post_x,post_y,post_z,rcm_x,rcm_y,rcm_z,trocar_x,trocar_y,trocar_z,"
           "shaft_fraction";
  }
  out << "\n" << std::setprecision(17);
  Data data(model);
  RcmState rcm_state(model);
  for (const PointRecord& p : result.points) {
    ForwardKinematics(model, data, p.q);
    out << p.index;
    WriteXyz(out, instance.path[static_cast<std::size_t>(p.index)].translation());
    WriteXyz(out, data.X_BF[static_cast<std::size_t>(model.tip_frame())].translation());
    if (rcm) {
      RcmGeometry at_point = *rcm;  // the point's trocar (it may move)
      at_point.p_trocar_B = p.trocar;
      // p_rcm is only drawn; its error is in points.csv.
      const bool defined = ComputeRcm(model, data, at_point, rcm_state);
      WriteXyz(out, data.X_BF[static_cast<std::size_t>(rcm->pre_frame)].translation());
      WriteXyz(out, data.X_BF[static_cast<std::size_t>(rcm->post_frame)].translation());
      if (defined) {
        WriteXyz(out, rcm_state.p_rcm_B);
      } else {
        out << ",,,";
      }
      WriteXyz(out, p.trocar);
      out << ',';
      if (defined) out << p.shaft_fraction;
    }
    out << "\n";
  }
}

std::string SetupRefusal(const ScenarioInstance& instance, const std::string& solver,
                         bool manipulability) {
  std::unique_ptr<IkSolver> probe = CreateSolver(solver);
  SolverSettings settings = instance.scenario.solver;
  settings.manipulability = manipulability;
  try {
    SetupForScenario(*probe, instance, settings);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TrackResult RunTrackScenario(const ScenarioInstance& instance, const std::string& solver_name,
                             std::optional<bool> manipulability, const std::string& out,
                             const VectorX* start) {
  std::unique_ptr<IkSolver> solver;
  try {
    solver = CreateSolver(solver_name);
  } catch (const InputError& e) {
    throw UsageError(std::string("--solver: ") + e.what());
  }
  SolverSettings settings = instance.scenario.solver;
  if (manipulability) settings.manipulability = *manipulability;
  try {
    SetupForScenario(*solver, instance, settings);
  } catch (const InputError& e) {
    // A solver that cannot take the scenario's stack says so without the file.
    const std::string& file = instance.scenario.file;
    const std::string what = e.what();
    if (file.empty() || what.rfind(file, 0) == 0) throw;
    throw InputError(file + ": " + what);
  }
  TrackResult result =
      start != nullptr ? TrackPath(*solver, instance, *start) : TrackPath(*solver, instance);
  if (!out.empty()) {
    std::ofstream points = OpenForWriting(out, "points.csv");
    WritePointsCsv(result, points);
    std::ofstream geometry = OpenForWriting(out, "geometry.csv");
    WriteGeometryCsv(instance, result, geometry);
  }
  return result;
}

TrackResult RunTrack(const TrackArguments& args) {
  const std::optional<bool> manipulability = ParseOnOff(args.manipulability, "--manipulability");
  const ScenarioInstance instance = LoadTrackScenario(args.scenario, args.points);
  return RunTrackScenario(instance, args.solver, manipulability, args.out);
}

void PrintSolvers(std::ostream& out) {
  for (const std::string& name : SolverNames()) {
    out << name << "\t" << SolverDescription(name) << "\n";
  }
}

}  // namespace rcmik::cli
