// The NLP backends (`ipopt`, `nlopt`, `ceres`) on the paper's scenarios, their
// agreement, and unreachable targets. Solvers are created directly (not from
// the registry) so that each backend is tested on its own.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "solvers/nlp/ceres_solver.h"
#include "solvers/nlp/ipopt_solver.h"
#include "solvers/nlp/nlopt_solver.h"
#include "solvers/tracking.h"

namespace rcmik {
namespace {

std::unique_ptr<IkSolver> MakeBackend(const std::string& name) {
  if (name == "nlopt") return std::make_unique<NloptSolver>();
  if (name == "ceres") return std::make_unique<CeresSolver>();
  if (name == "ipopt") return std::make_unique<IpoptSolver>();
  return nullptr;
}

std::string ScenarioFile(const std::string& name) {
  return std::string(RCMIK_DATA_DIR) + "/scenarios/" + name + ".yaml";
}

// Points per scenario in the tracking test (the scenarios have 100).
constexpr int kTrackPoints = 20;
// The first point is far from q0 (up to 2.8 rad in orientation): the tests
// give every point 200 ms instead of the scenarios' 10 ms so that a slow
// first solve on a loaded machine does not fail the test; the measured times
// are in docs/nlp_solvers.md.
constexpr double kTestTimeMs = 200.0;

struct TrackCase {
  std::string backend, scenario;
  bool manipulability;
};

std::string CaseName(const testing::TestParamInfo<TrackCase>& info) {
  return info.param.backend + "_" + info.param.scenario + (info.param.manipulability ? "_m" : "");
}

class NlpTrackTest : public testing::TestWithParam<TrackCase> {};

TEST_P(NlpTrackTest, EveryPointConvergesWithinLimits) {
  const TrackCase& c = GetParam();
  Scenario scenario = LoadScenario(ScenarioFile(c.scenario));
  scenario.solver.manipulability = c.manipulability;
  scenario.solver.max_time_ms = kTestTimeMs;
  const ScenarioInstance instance = InstantiateScenario(scenario, kTrackPoints);
  auto solver = MakeBackend(c.backend);
  ASSERT_NE(solver, nullptr);
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  const TrackResult result = TrackPath(*solver, instance);
  const TrackSummary& s = result.summary;
  for (const PointRecord& p : result.points) {
    EXPECT_EQ(p.status, SolveStatus::kConverged)
        << "point " << p.index << ": " << ToString(p.status) << " pose " << p.pose_error << " rcm "
        << p.rcm_error_m;
  }
  EXPECT_EQ(s.converged, s.points);
  EXPECT_LT(s.max_pose_error, 1e-5);
  EXPECT_LT(s.max_rcm_error_m, 1e-5);
  EXPECT_EQ(s.joint_limit_violations, 0);
  EXPECT_GT(s.min_manipulability, 0.0);
}

std::vector<TrackCase> TrackCases() {
  std::vector<TrackCase> cases;
  for (const char* backend : {"nlopt", "ceres", "ipopt"}) {
    for (const char* scenario :
         {"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous", "kc2_lissajous"}) {
      for (bool m : {true, false}) cases.push_back({backend, scenario, m});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, NlpTrackTest, testing::ValuesIn(TrackCases()), CaseName);

// Unreachable targets end in a non-converged status, within the budget,
// with a finite q inside the limits and no exception.
class NlpUnreachableTest : public testing::TestWithParam<std::string> {};

void ExpectCleanFailure(IkSolver& solver, const ScenarioInstance& instance, const Pose& target) {
  SolveResult result;
  ASSERT_NO_THROW(solver.Solve(target, instance.scenario.q0, result));
  EXPECT_NE(result.status, SolveStatus::kConverged);
  EXPECT_TRUE(result.q.allFinite());
  EXPECT_TRUE(std::isfinite(result.pose_error));
  EXPECT_TRUE(std::isfinite(result.rcm_error));
  EXPECT_TRUE(((result.q - instance.model.lower_limits()).array() >= 0.0).all());
  EXPECT_TRUE(((instance.model.upper_limits() - result.q).array() >= 0.0).all());
  // The budget plus the granularity of one iteration and of the backends' clocks.
  EXPECT_LT(result.solve_time_us, 1e3 * (solver.settings().max_time_ms + 20.0));
}

TEST_P(NlpUnreachableTest, TargetThreeMetresAway) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  auto solver = MakeBackend(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  Pose target = instance.path[0];
  target.translation() += Vector3(3.0, 0.0, 0.0);
  ExpectCleanFailure(*solver, instance, target);

  Scenario free_scenario = LoadScenario(ScenarioFile("kc2_lissajous"));
  const ScenarioInstance free_instance = InstantiateScenario(free_scenario, 2);
  auto free_solver = MakeBackend(GetParam());
  free_solver->Setup(free_instance.model, free_instance.rcm, free_instance.scenario.solver);
  Pose free_target = free_instance.path[0];
  free_target.translation() += Vector3(0.0, 0.0, 3.0);
  ExpectCleanFailure(*free_solver, free_instance, free_target);
}

TEST_P(NlpUnreachableTest, TrocarOneMetreFromTheShaft) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  scenario.rcm->trocar += Vector3(0.0, 0.0, -1.0);
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  auto solver = MakeBackend(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  ExpectCleanFailure(*solver, instance, instance.path[0]);
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpUnreachableTest, testing::Values("nlopt", "ceres", "ipopt"));

// `ipopt` and `nlopt` solve the same NLP: from the same seed (the converged
// previous point) they reach the same local optimum on a fixed set of points.
// The objective is flat along the self-motion (w_reg = 0.01, m near its
// maximum), so the backends' stopping rules leave q up to ~1.4e-4 rad and m
// ~3e-6 apart (measured): the tolerances are 1e-3 rad and 1e-5.
TEST(NlpAgreementTest, IpoptAndNloptReachTheSameOptimum) {
  for (const char* name : {"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous", "kc2_lissajous"}) {
    for (bool m : {true, false}) {
      Scenario scenario = LoadScenario(ScenarioFile(name));
      scenario.solver.manipulability = m;
      scenario.solver.max_time_ms = kTestTimeMs;
      const ScenarioInstance instance = InstantiateScenario(scenario, kTrackPoints);
      NloptSolver nlopt_solver;
      IpoptSolver ipopt_solver;
      nlopt_solver.Setup(instance.model, instance.rcm, instance.scenario.solver);
      ipopt_solver.Setup(instance.model, instance.rcm, instance.scenario.solver);
      SolveResult seed, a, b;
      nlopt_solver.Solve(instance.path[0], instance.scenario.q0, seed);
      ASSERT_EQ(seed.status, SolveStatus::kConverged) << name;
      for (int i : {1, 5, 10}) {
        nlopt_solver.Solve(instance.path[i], seed.q, a);
        ipopt_solver.Solve(instance.path[i], seed.q, b);
        ASSERT_EQ(a.status, SolveStatus::kConverged) << name << " point " << i;
        ASSERT_EQ(b.status, SolveStatus::kConverged) << name << " point " << i;
        EXPECT_LT((a.q - b.q).lpNorm<Eigen::Infinity>(), 1e-3)
            << name << " m " << m << " point " << i;
        EXPECT_NEAR(a.manipulability, b.manipulability, 1e-5) << name << " point " << i;
        seed = a;
      }
    }
  }
}

}  // namespace
}  // namespace rcmik
