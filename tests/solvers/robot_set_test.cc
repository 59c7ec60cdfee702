// Every registered solver on the robot test set of docs/chains.md (issue 10):
// UR5e, Franka Emika Panda, KUKA LBR iiwa 14 R820 (with a prismatic insertion
// stage) and UFACTORY xArm 7 arms with wristed tools, each on its RCM helix
// and its unconstrained Lissajous scenario, with manipulability optimisation
// off and on. The scenario files have no `solver:` section: these are
// rcmik's defaults, as a new user who writes no gains would run them.
//
// One test case per (chain, solver). Expected:
//  - every path point converges (status `converged`), both scenarios, both
//    settings of manipulability;
//  - hqp, hqp3 and nsp with manipulability on reach an average m of at least
//    0.9 x ipopt's on the same scenario (ipopt maximises the exact m(q) per
//    point, so it is the reference of what optimisation can reach).
//
// Budget: the path resampled to kPathPoints, max_time_ms = 1e4 so that the
// iteration budget (the default max_iterations) decides and results do not
// depend on the machine's load.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/data_files.h"

namespace rcmik {
namespace {

constexpr int kPathPoints = 20;
constexpr double kTimeBudgetMs = 1e4;         // ms per point: iterations decide
constexpr double kManipulabilityRatio = 0.9;  // of ipopt's average m

const char* const kChains[] = {"ur5e_wrist", "panda_wrist", "iiwa_insertion", "xarm7_wrist3"};
const char* const kKinds[] = {"helix_rcm", "lissajous"};

using testing::ScenarioFile;

TrackResult RunScenario(const std::string& scenario_name, const std::string& solver_name,
                        bool manipulability) {
  Scenario scenario = LoadScenario(ScenarioFile(scenario_name));
  scenario.solver.manipulability = manipulability;
  scenario.solver.max_time_ms = kTimeBudgetMs;
  const ScenarioInstance instance = InstantiateScenario(scenario, kPathPoints);
  auto solver = CreateSolver(solver_name);
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  return TrackPath(*solver, instance);
}

std::string Describe(const TrackSummary& s) {
  std::ostringstream out;
  out << s.converged << "/" << s.points << " converged, avg m " << s.avg_manipulability
      << ", max pose error " << s.max_pose_error << ", max RCM error " << s.max_rcm_error_m
      << " m, avg iterations " << s.avg_iterations;
  return out.str();
}

// ipopt's average m with manipulability on, once per scenario in this process.
double IpoptAverageManipulability(const std::string& scenario_name) {
  static std::map<std::string, double> cache;
  const auto found = cache.find(scenario_name);
  if (found != cache.end()) return found->second;
  const TrackResult reference = RunScenario(scenario_name, "ipopt", /*manipulability=*/true);
  std::cout << "[robot_set] reference " << scenario_name
            << " ipopt on: " << Describe(reference.summary) << "\n";
  return cache[scenario_name] = reference.summary.avg_manipulability;
}

bool ComparedWithIpopt(const std::string& solver) {
  if (!SolverAvailable("ipopt")) return false;  // an optional backend
  return solver == "hqp" || solver == "hqp3" || solver == "nsp";
}

struct RobotSetCase {
  std::string chain, solver;
};

void PrintTo(const RobotSetCase& c, std::ostream* os) { *os << c.chain << " / " << c.solver; }

class RobotSet : public ::testing::TestWithParam<RobotSetCase> {};

TEST_P(RobotSet, EveryPointConvergesWithDefaultSettings) {
  const RobotSetCase& c = GetParam();
  for (const char* kind : kKinds) {
    const std::string scenario = c.chain + "_" + kind;
    for (bool manipulability : {false, true}) {
      const std::string what =
          scenario + ", " + c.solver + ", manipulability " + (manipulability ? "on" : "off");
      const TrackResult result = RunScenario(scenario, c.solver, manipulability);
      std::cout << "[robot_set] " << what << ": " << Describe(result.summary) << "\n";
      ASSERT_EQ(result.points.size(), static_cast<std::size_t>(kPathPoints)) << what;
      for (const PointRecord& p : result.points) {
        EXPECT_EQ(p.status, SolveStatus::kConverged)
            << what << ", point " << p.index << ": status " << ToString(p.status) << ", pose error "
            << p.pose_error << ", RCM error " << p.rcm_error_m << " m, iterations " << p.iterations
            << ", m " << p.manipulability;
      }
      if (manipulability && ComparedWithIpopt(c.solver)) {
        const double reference = IpoptAverageManipulability(scenario);
        EXPECT_GE(result.summary.avg_manipulability, kManipulabilityRatio * reference)
            << what << ": average m " << result.summary.avg_manipulability << ", ipopt's "
            << reference << " (required: " << kManipulabilityRatio << " x ipopt's)";
      }
    }
  }
}

std::vector<RobotSetCase> Cases() {
  std::vector<RobotSetCase> cases;
  for (const char* chain : kChains) {
    for (const std::string& solver : SolverNames()) cases.push_back({chain, solver});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Chains, RobotSet, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<RobotSetCase>& p) {
                           return p.param.chain + "_" + p.param.solver;
                         });

}  // namespace
}  // namespace rcmik
