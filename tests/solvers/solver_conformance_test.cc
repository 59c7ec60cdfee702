// One conformance suite for every registered solver: the same scenarios and
// hostile inputs, checked on the returned q by forward kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kinematics/input_error.h"
#include "kinematics/se3.h"
#include "problems/scenario.h"
#include "solvers/hqp/hierarchical_qp_solver.h"
#include "solvers/registry.h"
#include "solvers/tracking.h"

namespace rcmik {
namespace {

constexpr int kPathPoints = 15;
// Solve may overrun max_time_ms by one iteration plus the final FK check; the
// slack is generous because the machine may be loaded and the suite also runs
// under ASan + UBSan (one ipopt iteration took up to 100 ms there): this
// checks that no solve hangs, not how fast it is (speed is measured in bench/).
constexpr double kTimeBudgetSlackMs = 1000.0;

std::string ScenarioFile(const std::string& name) {
  return std::string(RCMIK_DATA_DIR) + "/scenarios/" + name + ".yaml";
}

bool WithinLimits(const Model& model, const VectorX& q) {
  return q.allFinite() && (q.array() >= model.lower_limits().array()).all() &&
         (q.array() <= model.upper_limits().array()).all();
}

class EverySolver : public ::testing::TestWithParam<std::string> {};

TEST_P(EverySolver, ReturnsFiniteConfigurationsWithinLimitsOnThePaperScenarios) {
  for (const char* name : {"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous", "kc2_lissajous"}) {
    for (bool manipulability : {false, true}) {
      Scenario scenario = LoadScenario(ScenarioFile(name));
      scenario.solver.manipulability = manipulability;
      scenario.solver.max_time_ms = 2.0;
      const ScenarioInstance instance = InstantiateScenario(scenario, kPathPoints);
      auto solver = CreateSolver(GetParam());
      solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
      const TrackResult result = TrackPath(*solver, instance);
      ASSERT_EQ(result.points.size(), static_cast<std::size_t>(kPathPoints));
      for (const PointRecord& p : result.points) {
        EXPECT_TRUE(WithinLimits(instance.model, p.q)) << name << " point " << p.index;
        EXPECT_TRUE(std::isfinite(p.pose_error) && std::isfinite(p.manipulability));
        if (p.status == SolveStatus::kConverged) {
          EXPECT_LT(p.pose_error, scenario.solver.max_error) << name << " point " << p.index;
          EXPECT_LT(p.rcm_error_m, scenario.solver.rcm_error_max) << name << " point " << p.index;
        }
        EXPECT_LT(p.solve_us, 1e3 * (scenario.solver.max_time_ms + kTimeBudgetSlackMs));
      }
    }
  }
}

TEST_P(EverySolver, ConvergesToANearbyReachableTarget) {
  for (const char* name : {"kc1_lissajous", "kc2_lissajous", "kc2_helix_rcm"}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    scenario.solver.manipulability = false;
    scenario.solver.max_time_ms = 1000.0;  // correctness here, not speed (a loaded machine)
    const ScenarioInstance instance = InstantiateScenario(scenario, 2);
    auto solver = CreateSolver(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    // The target is the pose at q0 itself, moved 1 mm along the tool axis:
    // reachable while keeping the shaft in the trocar.
    Data data(instance.model);
    ForwardKinematics(instance.model, data, scenario.q0);
    Pose target = data.X_BF[instance.model.tip_frame()];
    SolveResult seed_result;
    if (instance.rcm) {
      // First close the q0 trocar gap by solving for the pose at q0.
      solver->Solve(target, scenario.q0, seed_result);
      ASSERT_EQ(seed_result.status, SolveStatus::kConverged) << name << ": " << seed_result.message;
    } else {
      seed_result.q = scenario.q0;
    }
    ForwardKinematics(instance.model, data, seed_result.q);
    target = data.X_BF[instance.model.tip_frame()];
    target.translation() += 1e-3 * Vector3(0.3, -0.2, 0.9).normalized();
    SolveResult result;
    solver->Solve(target, seed_result.q, result);
    EXPECT_EQ(result.status, SolveStatus::kConverged) << name << ": " << result.message;
    // Independent check of the returned q by forward kinematics.
    ForwardKinematics(instance.model, data, result.q);
    EXPECT_LT(PoseError(data.X_BF[instance.model.tip_frame()], target).norm(),
              scenario.solver.max_error);
    EXPECT_TRUE(WithinLimits(instance.model, result.q));
  }
}

TEST_P(EverySolver, UnreachableTargetAndInfeasibleTrocarGiveAStatus) {
  Scenario scenario = LoadScenario(ScenarioFile("kc2_helix_rcm"));
  scenario.solver.max_time_ms = 3.0;
  {
    const ScenarioInstance instance = InstantiateScenario(scenario, 2);
    auto solver = CreateSolver(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    Pose far = instance.path[0];
    far.translation() += Vector3(3.0, 0.0, 0.0);  // 3 m away: out of reach
    SolveResult result;
    solver->Solve(far, scenario.q0, result);
    EXPECT_NE(result.status, SolveStatus::kConverged);
    EXPECT_TRUE(WithinLimits(instance.model, result.q));
    EXPECT_LT(result.solve_time_us, 1e3 * (scenario.solver.max_time_ms + kTimeBudgetSlackMs));
  }
  {
    // A trocar 1 m away: the infinite shaft line may still reach it (p_rcm is
    // not constrained to the shaft segment), so either status is possible;
    // a reported convergence must hold by forward kinematics.
    scenario.rcm->trocar += Vector3(0.0, 1.0, 0.0);
    const ScenarioInstance instance = InstantiateScenario(scenario, 2);
    auto solver = CreateSolver(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    SolveResult result;
    solver->Solve(instance.path[0], scenario.q0, result);
    EXPECT_TRUE(WithinLimits(instance.model, result.q));
    EXPECT_TRUE(std::isfinite(result.pose_error) && std::isfinite(result.rcm_error));
    if (result.status == SolveStatus::kConverged) {
      EXPECT_LT(result.rcm_error, scenario.solver.rcm_error_max);
    }
    EXPECT_LT(result.solve_time_us, 1e3 * (scenario.solver.max_time_ms + kTimeBudgetSlackMs));
  }
  {
    const ScenarioInstance instance = InstantiateScenario(scenario, 2);
    auto solver = CreateSolver(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    Pose nan_target = instance.path[0];
    nan_target.translation().x() = std::nan("");
    SolveResult result;
    solver->Solve(nan_target, scenario.q0, result);
    EXPECT_EQ(result.status, SolveStatus::kNumericalError);
    EXPECT_TRUE(result.q.allFinite());
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, EverySolver, ::testing::ValuesIn(SolverNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// The differential solvers on the four paper scenarios: every point converges
// with the pose and RCM errors under tolerance, no step needs the joint-limit
// clamp, and manipulability optimisation raises the average m.
struct QpScenarioCase {
  std::string solver, scenario;
};

class QpSolversOnPaperScenarios : public ::testing::TestWithParam<QpScenarioCase> {};

TEST_P(QpSolversOnPaperScenarios, EveryPointConvergesAndOptimisationRaisesManipulability) {
  double average_m[2] = {0.0, 0.0};
  for (bool manipulability : {false, true}) {
    Scenario scenario = LoadScenario(ScenarioFile(GetParam().scenario));
    scenario.solver.manipulability = manipulability;
    scenario.solver.max_time_ms = 1000.0;  // iterations decide, not the machine's load
    const ScenarioInstance instance = InstantiateScenario(scenario);
    auto solver = CreateSolver(GetParam().solver);
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    const TrackResult result = TrackPath(*solver, instance);
    EXPECT_EQ(result.summary.converged, result.summary.points)
        << "manipulability " << manipulability;
    EXPECT_EQ(result.summary.limit_clamps, 0);
    EXPECT_EQ(result.summary.joint_limit_violations, 0);
    EXPECT_LT(result.summary.max_pose_error, scenario.solver.max_error);
    EXPECT_LT(result.summary.max_rcm_error_m, scenario.solver.rcm_error_max);
    average_m[manipulability] = result.summary.avg_manipulability;
  }
  EXPECT_GT(average_m[1], average_m[0]);
}

std::vector<QpScenarioCase> DifferentialSolverCases() {
  std::vector<QpScenarioCase> cases;
  for (const char* solver : {"hqp", "hqp3", "wqp", "nsp"}) {
    for (const char* scenario :
         {"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous", "kc2_lissajous"}) {
      cases.push_back({solver, scenario});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Paper, QpSolversOnPaperScenarios,
                         ::testing::ValuesIn(DifferentialSolverCases()),
                         [](const ::testing::TestParamInfo<QpScenarioCase>& p) {
                           return p.param.solver + "_" + p.param.scenario;
                         });

// `start: first_point`: one common solve of the first point from q0, checked
// by forward kinematics; q0 otherwise; a clear error when that solve fails.
TEST(StartConfiguration, SolvesTheFirstPointOnceFromQ0) {
  Scenario scenario = LoadScenario(ScenarioFile("kc2_helix_rcm"));
  ASSERT_EQ(scenario.start, StartMode::kFirstPoint);
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  const VectorX q = StartConfiguration(instance);
  ASSERT_TRUE(WithinLimits(instance.model, q));
  IkProblem problem(instance.model, instance.rcm, scenario.solver);
  problem.Evaluate(q, instance.path.front(), /*with_tasks=*/false);
  EXPECT_LT(problem.pose_error(), scenario.solver.max_error);
  EXPECT_LT(problem.rcm_error(), scenario.solver.rcm_error_max);
  EXPECT_GT((q - scenario.q0).norm(), 1.0);  // far from q0: the 163 deg reorientation

  scenario.start = StartMode::kQ0;
  EXPECT_EQ(StartConfiguration(InstantiateScenario(scenario, 5)), scenario.q0);

  scenario.start = StartMode::kFirstPoint;
  scenario.rcm->trocar = Vector3(3.0, 3.0, 3.0);  // no shaft reaches it with the tip on the path
  try {
    StartConfiguration(InstantiateScenario(scenario, 5));
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kc2_helix_rcm.yaml: start: first_point:"),
              std::string::npos)
        << e.what();
  }
}

// Strictness of the cascade: adding lower levels leaves the level-1 (RCM)
// task value unchanged.
TEST(HierarchicalQp, LowerLevelsDoNotChangeTheRcmLevel) {
  Scenario scenario = LoadScenario(ScenarioFile("kc2_helix_rcm"));
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  HierarchicalQpSolver rcm_only("rcm_only", {{Task::kRcm}});
  HierarchicalQpSolver cascade("cascade", {{Task::kRcm}, {Task::kPose, Task::kManipulability}});
  rcm_only.Setup(instance.model, instance.rcm, instance.scenario.solver);
  cascade.Setup(instance.model, instance.rcm, instance.scenario.solver);
  const int n = instance.model.num_joints();
  VectorX qdot_1(n), qdot_2(n);
  for (std::size_t i = 0; i < instance.path.size(); ++i) {
    const VectorX q = scenario.q0 + 0.05 * VectorX::LinSpaced(n, -1.0, 1.0) * double(i);
    ASSERT_EQ(rcm_only.Step(instance.path[i], q, qdot_1), StepStatus::kOk);
    ASSERT_EQ(cascade.Step(instance.path[i], q, qdot_2), StepStatus::kOk);
    ASSERT_EQ(cascade.num_active_levels(), 2);
    const IkProblem& p = cascade.problem();
    const double residual_1 = (p.rcm_task_A() * qdot_1 - p.rcm_task_b()).norm();
    const double residual_2 = (p.rcm_task_A() * qdot_2 - p.rcm_task_b()).norm();
    EXPECT_NEAR(residual_2, residual_1, 1e-9) << "point " << i;
    // And the lower level did change the motion (the test can fail).
    EXPECT_GT((qdot_2 - qdot_1).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace rcmik
