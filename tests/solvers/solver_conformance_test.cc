// One conformance suite for every registered solver: the same scenarios and
// hostile inputs, checked on the returned q by forward kinematics.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/problems/stack.h"
#include "rcmik/solvers/hqp/hierarchical_qp_solver.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/restoration.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/data_files.h"
#include "tests/support/input_error_message.h"
#include "tests/support/stack_of_types.h"

namespace rcmik {
namespace {

constexpr int kPathPoints = 15;
// Solve may overrun max_time_ms by one iteration plus the final FK check; the
// slack is generous because the machine may be loaded and the suite also runs
// under ASan + UBSan (one ipopt iteration took up to 100 ms there): this
// checks that no solve hangs, not how fast it is (speed is measured in bench/).
constexpr double kTimeBudgetSlackMs = 1000.0;

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::ScenarioFile;

bool WithinLimits(const Model& model, const VectorX& q) {
  return q.allFinite() && (q.array() >= model.lower_limits().array()).all() &&
         (q.array() <= model.upper_limits().array()).all();
}

// A stack of the given task types per level (rcmik/problems/stack.h), with the
// scenario's gains.
Stack Levels(const ScenarioInstance& instance, const std::vector<std::vector<std::string>>& types) {
  const Scenario& s = instance.scenario;
  return testing::StackOfTypes(instance.model, types, s.rcm ? s.rcm->shaft_from : "",
                               s.rcm ? s.rcm->shaft_to : "", s.solver);
}

// A strict cascade over `types`.
std::unique_ptr<IkSolver> Cascade(const ScenarioInstance& instance,
                                  const std::vector<std::vector<std::string>>& types) {
  auto solver = std::make_unique<HierarchicalQpSolver>(
      "cascade", HierarchicalQpSolver::Priorities::kStrict, StackLayout::kTwoLevel);
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver, Levels(instance, types));
  return solver;
}

// |J qdot + K_r c| of the first equality task of `type` in the solver's
// stack, at its last evaluation: the residual of the linearised row
// J qdot = -K_r c that hqp solves (eq. 1).
double TaskResidual(const IkSolver& solver, std::string_view type, const VectorX& qdot) {
  const IkEvaluation& p = solver.evaluation();
  for (int k = 0; k < p.stack().num_levels(); ++k) {
    for (int i = 0; i < static_cast<int>(p.stack().levels[k].size()); ++i) {
      const StackTask& t = p.stack().levels[k][i];
      if (t.task->type() != type) continue;
      const IkEvaluation::TaskRows& rows = p.level_rows(k, i);
      return (rows.jacobian * qdot + t.gain * rows.value).norm();
    }
  }
  ADD_FAILURE() << "no task " << type << " in " << solver.name() << "'s stack";
  return 0.0;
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

// An axis task turns the tool axis to the target's from any start but the
// exactly opposite one: KC-1 without RCM, tasks [[axis]], the target the tip
// pose at q0 with the orientation turned about the tip's x axis, one Solve
// from q0 with default settings. Before the axis rows were a_E's geodesic
// offset (rcmik/tasks/pose_task.h), hqp, nsp and ceres ended at the opposite
// axis (180 deg) from 91 deg on, and every solver from 179.4 deg.
TEST_P(EverySolver, AnAxisTaskTurnsTheAxisFromFarOff) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_lissajous"));
  scenario.solver.max_time_ms = 1000.0;  // iterations decide, not the machine's load
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  const Model& model = instance.model;
  auto solver = CreateSolver(GetParam());
  solver->Setup(model, std::nullopt, instance.scenario.solver, Levels(instance, {{"axis"}}));
  Data data(model);
  ForwardKinematics(model, data, scenario.q0);
  const Pose start = data.X_BF[model.tip_frame()];
  for (const double degrees : {60.0, 120.0, 150.0, 179.4}) {
    Pose target = start;
    target.linear() =
        start.linear() *
        Eigen::AngleAxisd(degrees * M_PI / 180.0, Vector3::UnitX()).toRotationMatrix();
    SolveResult result;
    solver->Solve(target, scenario.q0, result);
    ForwardKinematics(model, data, result.q);
    const Pose& X_BE = data.X_BF[model.tip_frame()];
    const double angle =
        std::acos(std::clamp(X_BE.linear().col(2).dot(target.linear().col(2)), -1.0, 1.0));
    EXPECT_EQ(result.status, SolveStatus::kConverged) << degrees << " deg: " << result.message;
    EXPECT_LT(angle, scenario.solver.max_error) << degrees << " deg";
    EXPECT_LT((X_BE.translation() - target.translation()).norm(), scenario.solver.max_error);
  }
}

// A joint whose limits coincide (the URDF allows lower == upper) stays where
// it is and the others solve the point: KC-1 without RCM, joint_2 fixed at
// q0's -0.17 rad, a target 1 mm from the tip at q0. ceres, which refuses a
// box of zero width, ended every such point `fallback` (5 of 5 in a sweep).
TEST_P(EverySolver, AJointWithEqualLimitsStaysFixed) {
  std::ifstream file(std::string(RCMIK_DATA_DIR) + "/urdf/kc1.urdf");
  std::stringstream text;
  text << file.rdbuf();
  std::string urdf = text.str();
  const std::string limit = R"(<limit lower="-2.41" upper="2.41")";
  const std::size_t at = urdf.find(limit, urdf.find(R"(<joint name="joint_2")"));
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, limit.size(), R"(<limit lower="-0.17" upper="-0.17")");
  const Model model = Model::FromUrdfString(urdf, "base_link", "link_ee", "kc1 with joint_2 fixed");
  ASSERT_EQ(model.lower_limits()[1], model.upper_limits()[1]);
  Scenario scenario = LoadScenario(ScenarioFile("kc1_lissajous"));
  SolverSettings settings = scenario.solver;
  settings.max_time_ms = 1000.0;  // iterations decide, not the machine's load
  auto solver = CreateSolver(GetParam());
  solver->Setup(model, std::nullopt, settings);
  Data data(model);
  ForwardKinematics(model, data, scenario.q0);
  Pose target = data.X_BF[model.tip_frame()];
  target.translation() += 1e-3 * Vector3(0.3, -0.2, 0.9).normalized();
  SolveResult result;
  solver->Solve(target, scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
  EXPECT_EQ(result.q[1], -0.17);
  ForwardKinematics(model, data, result.q);
  EXPECT_LT(PoseError(data.X_BF[model.tip_frame()], target).norm(), settings.max_error);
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
  const IkProblem definition(instance.model, instance.rcm, scenario.solver);
  IkEvaluation problem(definition);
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
  const auto rcm_only = Cascade(instance, {{"rcm"}});
  const auto cascade_solver = Cascade(instance, {{"rcm"}, {"pose", "manipulability"}});
  auto& cascade = static_cast<HierarchicalQpSolver&>(*cascade_solver);
  const int n = instance.model.num_joints();
  VectorX qdot_1(n), qdot_2(n);
  for (std::size_t i = 0; i < instance.path.size(); ++i) {
    const VectorX q = scenario.q0 + 0.05 * VectorX::LinSpaced(n, -1.0, 1.0) * double(i);
    ASSERT_EQ(rcm_only->Step(instance.path[i], q, qdot_1), StepStatus::kOk);
    ASSERT_EQ(cascade.Step(instance.path[i], q, qdot_2), StepStatus::kOk);
    ASSERT_EQ(cascade.num_solved_levels(), 2);
    const double residual_1 = TaskResidual(cascade, "rcm", qdot_1);
    const double residual_2 = TaskResidual(cascade, "rcm", qdot_2);
    EXPECT_NEAR(residual_2, residual_1, 1e-9) << "point " << i;
    // And the lower level did change the motion (the test can fail).
    EXPECT_GT((qdot_2 - qdot_1).norm(), 1e-6);
  }
}

// SolveResult::limit_violation is the solver's own q before Solve's final
// clamp (a q outside the limits by more than 1e-9), and tracking counts it:
// a test solver whose DoSolve returns a fixed q.
class FixedAnswerSolver final : public IkSolver {
 public:
  std::string_view name() const override { return "fixed_answer"; }
  VectorX answer;
  SolveStatus status = SolveStatus::kConverged;

 protected:
  void DoSetup() override {}
  StepStatus DoStep(Eigen::Ref<VectorX> qdot) override {
    qdot.setZero();
    return StepStatus::kOk;
  }
  void DoSolve(const Pose&, SolveResult& result) override {
    result.q = answer;
    result.status = status;
  }
};

TEST(SolveResult, LimitViolationIsTheSolversOwnQBeforeTheClamp) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_lissajous"));
  const ScenarioInstance instance = InstantiateScenario(scenario, 3);
  const Model& model = instance.model;
  FixedAnswerSolver solver;
  solver.Setup(model, instance.rcm, instance.scenario.solver);
  // Pose at q0 is the target: q0 itself meets the tolerances.
  Data data(model);
  ForwardKinematics(model, data, scenario.q0);
  const Pose target = data.X_BF[model.tip_frame()];
  SolveResult result;

  solver.answer = scenario.q0;
  solver.Solve(target, scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kConverged);
  EXPECT_FALSE(result.limit_violation);

  // 1e-10 beyond a limit (under the 1e-9 slack): no violation. A joint with
  // a range under 2 pi, so that its limit is not q0's pose again.
  int joint = -1;
  for (int j = 0; j < model.num_joints() && joint < 0; ++j) {
    if (model.upper_limits()[j] - model.lower_limits()[j] < 2.0 * M_PI) joint = j;
  }
  ASSERT_GE(joint, 0);
  solver.answer = scenario.q0;
  solver.answer[joint] = model.upper_limits()[joint] + 1e-10;
  solver.Solve(target, scenario.q0, result);
  EXPECT_FALSE(result.limit_violation);

  // 1e-3 beyond: a violation; the returned q is clamped back (and so no
  // longer the target's configuration: not converged by FK).
  solver.answer[joint] = model.upper_limits()[joint] + 1e-3;
  solver.Solve(target, scenario.q0, result);
  EXPECT_TRUE(result.limit_violation);
  EXPECT_TRUE(WithinLimits(model, result.q));
  EXPECT_EQ(result.q[joint], model.upper_limits()[joint]);
  EXPECT_EQ(result.status, SolveStatus::kNumericalError) << result.message;
  solver.answer[joint] = model.lower_limits()[joint] - 1e-3;
  solver.Solve(target, scenario.q0, result);
  EXPECT_TRUE(result.limit_violation);

  // Set by DoSolve's q only: an invalid seed never reaches DoSolve.
  solver.answer[joint] = model.upper_limits()[joint] + 1e-3;
  VectorX bad_seed = scenario.q0;
  bad_seed[0] = std::nan("");
  solver.Solve(target, bad_seed, result);
  EXPECT_EQ(result.status, SolveStatus::kNumericalError);
  EXPECT_FALSE(result.limit_violation);
  // Reset at every Solve.
  solver.Solve(target, scenario.q0, result);
  EXPECT_TRUE(result.limit_violation);
  solver.answer = scenario.q0;
  solver.Solve(target, scenario.q0, result);
  EXPECT_FALSE(result.limit_violation);

  // Tracking counts the points and points.csv has the column (after pose_error).
  solver.answer[joint] = model.upper_limits()[joint] + 1e-3;
  const TrackResult track = TrackPath(solver, instance);
  EXPECT_EQ(track.summary.joint_limit_violations, 3);
  EXPECT_EQ(track.summary.limit_clamps, 0);  // steps, counted apart (there are none here)
  for (const PointRecord& p : track.points) EXPECT_TRUE(p.limit_violation);
  std::stringstream csv;
  WritePointsCsv(track, csv);
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(header.rfind("index,status,iterations,solve_us,manipulability,rcm_error_m,pose_error,"
                         "limit_violation,min_clearance_m,q_1,",
                         0),
            0u)
      << header;
  std::stringstream fields(row);
  std::string field;
  for (int column = 0; column <= 7; ++column) std::getline(fields, field, ',');
  EXPECT_EQ(field, "1");
}

// kFallback claims the tolerances like kConverged: Solve re-checks it by
// forward kinematics, and one that FK does not confirm is a numerical error.
TEST(SolveResult, FallbackIsCheckedByForwardKinematics) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_lissajous"));
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  FixedAnswerSolver solver;
  solver.Setup(instance.model, instance.rcm, instance.scenario.solver);
  Data data(instance.model);
  ForwardKinematics(instance.model, data, scenario.q0);
  const Pose target = data.X_BF[instance.model.tip_frame()];
  solver.status = SolveStatus::kFallback;
  solver.answer = scenario.q0;
  SolveResult result;
  solver.Solve(target, scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kFallback);
  solver.Solve(instance.path[0], scenario.q0, result);  // q0 is not on the path
  EXPECT_GT(result.pose_error, scenario.solver.max_error);
  EXPECT_EQ(result.status, SolveStatus::kNumericalError);
  EXPECT_NE(std::string(result.message).find("fallback"), std::string::npos) << result.message;
}

// Negative control of the strictness test: on a conflicting target (KC-1
// through the trocar with R_up, which its wrist cannot reach: no qdot meets
// both the linearised RCM and pose rows) the weighted `wqp` trades RCM
// residual for pose residual, while the strict `hqp` keeps the RCM level's
// residual of an RCM-only level to 1e-9. Without it the 1e-9 check above
// could pass for a solver that is not strict at all. Measured (q0 + offsets,
// 5 points): wqp's RCM residual 0.037-0.046 against hqp's 2.6e-9-2.0e-6 (=
// the RCM-only level's), wqp's pose residual 0.015-0.024 below hqp's.
TEST(HierarchicalQp, WeightedQpTradesTheRcmOnAConflictingTarget) {
  constexpr double kMargin = 1e-2;  // wqp's RCM change: > 3.5x this; hqp's: < 1e-9
  Scenario scenario = LoadScenario(ScenarioFile("kc1_conflict_rcm"));
  scenario.solver.manipulability = true;
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  const auto rcm_only_solver = Cascade(instance, {{"rcm"}});
  IkSolver& rcm_only = *rcm_only_solver;
  const std::unique_ptr<IkSolver> hqp = HierarchicalQpSolver::TwoLevel();
  const std::unique_ptr<IkSolver> wqp = HierarchicalQpSolver::Weighted();
  for (IkSolver* solver : {hqp.get(), wqp.get()}) {
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  }
  const int n = instance.model.num_joints();
  VectorX qdot_rcm(n), qdot_hqp(n), qdot_wqp(n);
  for (std::size_t i = 0; i < instance.path.size(); ++i) {
    const VectorX q = scenario.q0 + 0.05 * VectorX::LinSpaced(n, -1.0, 1.0) * double(i);
    ASSERT_EQ(rcm_only.Step(instance.path[i], q, qdot_rcm), StepStatus::kOk);
    ASSERT_EQ(hqp->Step(instance.path[i], q, qdot_hqp), StepStatus::kOk);
    ASSERT_EQ(wqp->Step(instance.path[i], q, qdot_wqp), StepStatus::kOk);
    // hqp's evaluation at q holds both rows ([[rcm], [pose, manipulability]]).
    const auto rcm_residual = [&](const VectorX& qdot) { return TaskResidual(*hqp, "rcm", qdot); };
    const auto pose_residual = [&](const VectorX& qdot) {
      return TaskResidual(*hqp, "pose", qdot);
    };
    EXPECT_NEAR(rcm_residual(qdot_hqp), rcm_residual(qdot_rcm), 1e-9) << "point " << i;
    EXPECT_GT(rcm_residual(qdot_wqp) - rcm_residual(qdot_rcm), kMargin) << "point " << i;
    // What wqp bought with it: a smaller pose residual than hqp's.
    EXPECT_LT(pose_residual(qdot_wqp), pose_residual(qdot_hqp)) << "point " << i;
  }
}

// `hqp3`'s third level: adding manipulability below {RCM}, {pose} leaves the
// pose level's residual (and the RCM level's) unchanged to 1e-9 while it does
// change qdot (the test can fail), on both chains with the RCM and one
// without. Measured with the scenarios' gains (at b9eeeed): pose residuals
// equal to 1e-16, qdot changed by 0.05 to 1.5. (Far from the target, at q0 + offsets
// as above, the pose level's step saturates the velocity bounds and leaves
// the manipulability level no freedom: qdot changed by < 1e-9 there.)
TEST(HierarchicalQp, ManipulabilityLevelDoesNotChangeThePoseLevel) {
  for (const char* name : {"kc2_helix_rcm", "kc1_helix_rcm", "kc1_lissajous"}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    scenario.solver.manipulability = true;
    const ScenarioInstance instance = InstantiateScenario(scenario, 5);
    const auto two_solver =
        instance.rcm ? Cascade(instance, {{"rcm"}, {"pose"}}) : Cascade(instance, {{"pose"}});
    IkSolver& two = *two_solver;
    const std::unique_ptr<IkSolver> hqp3 = HierarchicalQpSolver::ThreeLevel();
    hqp3->Setup(instance.model, instance.rcm, instance.scenario.solver);
    const int n = instance.model.num_joints();
    VectorX qdot_2(n), qdot_3(n);
    // At the solution of the previous path point (the restoration, from q0):
    // a tracking step, small enough that no velocity bound is active.
    const IkProblem definition(instance.model, instance.rcm, instance.scenario.solver);
    IkEvaluation problem(definition);
    Restoration restoration;
    restoration.Setup(problem);
    VectorX q = scenario.q0;
    for (std::size_t i = 1; i < instance.path.size(); ++i) {
      int iterations = 0;
      ASSERT_TRUE(restoration.Run(instance.path[i - 1], q, iterations, [] { return false; }));
      ASSERT_EQ(two.Step(instance.path[i], q, qdot_2), StepStatus::kOk);
      ASSERT_EQ(hqp3->Step(instance.path[i], q, qdot_3), StepStatus::kOk);
      const double pose_2 = TaskResidual(two, "pose", qdot_2);
      const double pose_3 = TaskResidual(two, "pose", qdot_3);
      EXPECT_NEAR(pose_3, pose_2, 1e-9) << name << " point " << i;
      if (instance.rcm) {
        EXPECT_NEAR(TaskResidual(two, "rcm", qdot_3), TaskResidual(two, "rcm", qdot_2), 1e-9)
            << name << " point " << i;
      }
      EXPECT_GT((qdot_3 - qdot_2).norm(), 1e-6) << name << " point " << i;
    }
  }
}

// A posture at the lowest level (a soft task: it leaves convergence alone)
// may pull the redundancy, but never keep the tasks above it from converging
// (IkSolver::first_soft_level(): its share of a step is cut first and kept
// only in a converging step), on KC-1 and a robot of the robot set, with
// default settings: before that, nsp stalled on every point of kc1_helix_rcm
// (pose error up to 1.3) and took 300 iterations per point.
TEST(StrictSolvers, APostureLevelNeverKeepsTheLevelsAboveFromConverging) {
  for (const char* name : {"kc1_helix_rcm", "iiwa_insertion_helix_rcm"}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    scenario.solver.max_time_ms = 1000.0;  // iterations decide, not the machine's load
    const ScenarioInstance instance = InstantiateScenario(scenario);
    const Scenario& s = instance.scenario;
    const TaskBuildContext context{instance.model, s.rcm->shaft_from, s.rcm->shaft_to};
    TaskSpec rcm, pose, posture;
    rcm.type = "rcm";
    pose.type = "pose";
    posture.type = "posture";
    posture.reference = s.q0;
    for (const char* solver_name : {"hqp", "hqp3", "nsp"}) {
      double distance[2] = {0.0, 0.0};  // mean |q - q0| without / with the posture
      for (bool with_posture : {false, true}) {
        std::vector<std::vector<TaskSpec>> levels = {{rcm}, {pose}};
        if (with_posture) levels.push_back({posture});
        auto solver = CreateSolver(solver_name);
        solver->Setup(instance.model, instance.rcm, s.solver,
                      BuildStack(levels, {}, context, s.solver));
        const TrackResult result = TrackPath(*solver, instance);
        EXPECT_EQ(result.summary.converged, result.summary.points)
            << name << " " << solver_name << " posture " << with_posture;
        EXPECT_LT(result.summary.max_pose_error, s.solver.max_error);
        EXPECT_LT(result.summary.max_rcm_error_m, s.solver.rcm_error_max);
        for (const PointRecord& point : result.points) {
          distance[with_posture] += (point.q - s.q0).norm() / result.points.size();
        }
      }
      // The posture did pull: the path stays nearer q0 than without it.
      EXPECT_LT(distance[1], distance[0]) << name << " " << solver_name;
    }
  }
}

// A task that conflicts at a lower level never drags the levels above it:
// on KC-2 with [[rcm], [position], [pose]] and the target turned 120 deg about
// the tip's y axis (the rotation is reachable only from some points of the
// path), every point keeps the RCM and the position (IkSolver::Correct cuts
// a lower level's share of a step that drags the levels above it; nsp
// solves those levels with their own saturations), with default settings,
// and hqp reaches the pose on most points. Before (ecee210), hqp and hqp3
// missed the position by up to 1.6 mm and converged on 10 of 30 points,
// nsp missed it by 8.4 mm; now 26 of 30 converge.
TEST(StrictSolvers, AConflictBelowNeverDragsTheLevelsAboveIt) {
  Scenario scenario = LoadScenario(ScenarioFile("kc2_helix_rcm"));
  scenario.solver.max_time_ms = 1000.0;  // iterations decide, not the machine's load
  scenario.start = StartMode::kQ0;       // the first point is tracked from q0 as the rest
  const double angle = 2.0 * std::acos(-1.0) / 3.0;
  scenario.path.orientation =
      scenario.path.orientation * Eigen::AngleAxisd(angle, Vector3::UnitY()).toRotationMatrix();
  const ScenarioInstance instance = InstantiateScenario(scenario, 30);
  const Scenario& s = instance.scenario;
  Data data(instance.model);
  for (const char* solver_name : {"hqp", "hqp3", "nsp"}) {
    auto solver = CreateSolver(solver_name);
    solver->Setup(instance.model, instance.rcm, s.solver,
                  Levels(instance, {{"rcm"}, {"position"}, {"pose"}}));
    const TrackResult result = TrackPath(*solver, instance);
    double max_position_error = 0.0;
    for (std::size_t i = 0; i < result.points.size(); ++i) {
      ForwardKinematics(instance.model, data, result.points[i].q);
      const Vector3 tip = data.X_BF[instance.model.tip_frame()].translation();
      max_position_error =
          std::max(max_position_error, (tip - instance.path[i].translation()).norm());
    }
    EXPECT_LT(max_position_error, 2.0 * s.solver.max_error) << solver_name;
    EXPECT_LT(result.summary.max_rcm_error_m, s.solver.rcm_error_max) << solver_name;
    // The conflict is real: the pose is not met on every point.
    EXPECT_LT(result.summary.converged, result.summary.points) << solver_name;
    if (std::string(solver_name) != "nsp") {
      EXPECT_GE(result.summary.converged, 20) << solver_name;
    }
  }
}

// An axis level whose target is the opposite of the tool axis at q0, under
// the RCM and a position level ([[rcm], [position], [axis]], KC-1's RCM
// helix, each point's target axis the reverse of q0's): near the opposite
// axis the axis rows grow to ~1e4 and two of them become nearly parallel,
// so the gram matrix of nsp's level (JP JP^T, entries ~1e8) has a pivot
// that rounding makes negative under the absolute regularisation; nsp then
// factorises again with a floor relative to its scale. Without that second
// factorisation the first point ended numerical_error after 2 iterations.
// The strict solvers keep the levels above the axis at every point.
TEST(StrictSolvers, AnOppositeAxisBelowTheRcmAndPosition) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  scenario.solver.max_time_ms = 1000.0;  // iterations decide, not the machine's load
  scenario.start = StartMode::kQ0;
  {
    const ScenarioInstance as_is = InstantiateScenario(scenario, 2);
    Data data(as_is.model);
    ForwardKinematics(as_is.model, data, scenario.q0);
    scenario.path.orientation =
        data.X_BF[as_is.model.tip_frame()].linear() *
        Eigen::AngleAxisd(std::acos(-1.0), Vector3::UnitX()).toRotationMatrix();
  }
  const ScenarioInstance instance = InstantiateScenario(scenario, 6);
  const Scenario& s = instance.scenario;
  Data data(instance.model);
  for (const char* solver_name : {"hqp", "hqp3", "nsp"}) {
    auto solver = CreateSolver(solver_name);
    solver->Setup(instance.model, instance.rcm, s.solver,
                  Levels(instance, {{"rcm"}, {"position"}, {"axis"}}));
    const TrackResult result = TrackPath(*solver, instance);
    for (std::size_t i = 0; i < result.points.size(); ++i) {
      const PointRecord& p = result.points[i];
      EXPECT_NE(p.status, SolveStatus::kNumericalError) << solver_name << " point " << i;
      ForwardKinematics(instance.model, data, p.q);
      const Vector3 tip = data.X_BF[instance.model.tip_frame()].translation();
      EXPECT_LT((tip - instance.path[i].translation()).norm(), 2.0 * s.solver.max_error)
          << solver_name << " point " << i;
      EXPECT_LT(p.rcm_error_m, s.solver.rcm_error_max) << solver_name << " point " << i;
    }
    if (std::string(solver_name) == "nsp") {
      EXPECT_EQ(result.summary.converged, result.summary.points);
    }
  }
}

// nsp takes a joint_limits task (its saturation keeps those limits at every
// level; it had refused the task, saying so), and the path is the same with
// and without it, on a level and as a constraint.
TEST(NullSpace, TakesTheJointLimitsItsSaturationKeeps) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  scenario.solver.max_time_ms = 1000.0;  // iterations decide, not the machine's load
  const ScenarioInstance instance = InstantiateScenario(scenario, 6);
  const auto track = [&](const Stack& stack) {
    auto solver = CreateSolver("nsp");
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver, stack);
    return TrackPath(*solver, instance);
  };
  const TrackResult without = track(Levels(instance, {{"rcm"}, {"pose"}}));
  const TrackResult level = track(Levels(instance, {{"rcm"}, {"pose", "joint_limits"}}));
  Stack with_constraint = Levels(instance, {{"rcm"}, {"pose"}});
  with_constraint.constraints = Levels(instance, {{"rcm", "joint_limits"}}).levels[0];
  with_constraint.constraints.erase(with_constraint.constraints.begin());  // the joint_limits entry
  const TrackResult constraint = track(with_constraint);
  for (std::size_t i = 0; i < without.points.size(); ++i) {
    EXPECT_EQ(level.points[i].q, without.points[i].q) << "point " << i;
    EXPECT_EQ(constraint.points[i].q, without.points[i].q) << "point " << i;
  }
  EXPECT_EQ(without.summary.converged, without.summary.points);
}

// TrackPath measures the scenario, not the solver's setup: a solver set up
// without the scenario's RCM, or for another chain, is refused (one without
// the RCM had tracked kc1_helix_rcm "converged", the shaft 54-78 mm off the
// trocar, its RCM errors 0), and one set up with another trocar tracks the
// scenario's (it had reported 7e-8 m with the trocar 48 mm off).
TEST(TrackPathTest, TheSolverMeetsTheScenariosRcm) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  scenario.solver.manipulability = false;
  scenario.solver.max_time_ms = 1e5;  // the iterations decide
  const ScenarioInstance instance = InstantiateScenario(scenario, 3);
  auto without = CreateSolver("hqp");
  without->Setup(instance.model, std::nullopt, instance.scenario.solver);
  EXPECT_THAT(InputErrorMessage([&] { TrackPath(*without, instance); }),
              AllOf(HasSubstr("TrackPath (kc1_helix_rcm, hqp)"),
                    HasSubstr("without an RCM, and the scenario has one")));
  const ScenarioInstance other =
      InstantiateScenario(LoadScenario(ScenarioFile("kc2_helix_rcm")), 3);
  auto kc2 = CreateSolver("hqp");
  SetupForScenario(*kc2, other, other.scenario.solver);
  EXPECT_THAT(InputErrorMessage([&] { TrackPath(*kc2, instance); }),
              HasSubstr("for another chain"));
  // The same links, joint_4's origin 4 cm further: another chain too (by the
  // link names alone it had been taken, its errors reported as the scenario's,
  // with the RCM 32 mm off by the scenario's model).
  std::ifstream file(std::string(RCMIK_DATA_DIR) + "/urdf/kc1.urdf");
  std::stringstream text;
  text << file.rdbuf();
  std::string urdf = text.str();
  const std::string origin = R"(<origin xyz="0 0.006375 -0.21038")";
  const std::size_t at = urdf.find(origin, urdf.find(R"(<joint name="joint_4")"));
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, origin.size(), R"(<origin xyz="0 0.006375 -0.25038")");
  const Model longer = Model::FromUrdfString(urdf, "base_link", "link_ee", "kc1, joint_4 longer");
  auto on_longer = CreateSolver("hqp");
  on_longer->Setup(
      longer,
      RcmGeometry::FromLinks(longer, "interface_link", "pitch_link", instance.rcm->p_trocar_B),
      instance.scenario.solver);
  EXPECT_THAT(InputErrorMessage([&] { TrackPath(*on_longer, instance); }),
              HasSubstr("for another chain"));

  auto reference = CreateSolver("hqp");
  SetupForScenario(*reference, instance, instance.scenario.solver);
  const TrackResult expected = TrackPath(*reference, instance);
  RcmGeometry moved = *instance.rcm;
  moved.p_trocar_B += Vector3(0.0, 0.048, 0.0);
  auto elsewhere = CreateSolver("hqp");
  elsewhere->Setup(instance.model, moved, instance.scenario.solver,
                   ScenarioStack(instance, elsewhere->default_layout()));
  const TrackResult tracked = TrackPath(*elsewhere, instance);
  ASSERT_EQ(tracked.points.size(), expected.points.size());
  Data data(instance.model);
  RcmState state(instance.model);
  for (std::size_t i = 0; i < tracked.points.size(); ++i) {
    EXPECT_EQ(tracked.points[i].q, expected.points[i].q) << "point " << i;
    EXPECT_EQ(tracked.points[i].status, SolveStatus::kConverged) << "point " << i;
    ForwardKinematics(instance.model, data, tracked.points[i].q);
    ASSERT_TRUE(ComputeRcm(instance.model, data, *instance.rcm, state, /*with_jacobian=*/false));
    EXPECT_LT(state.error, scenario.solver.rcm_error_max) << "point " << i;
    EXPECT_EQ(tracked.points[i].rcm_error_m, state.error) << "point " << i;
  }
}

// The clearance TrackPath reports is the scenario's constraints' at each
// returned q, whatever the solver was set up with: one set up without
// kc1_helix_sphere's sphere had reported no clearance at all, where 7 of its
// "converged" points had the shaft 7.4 mm inside the 3 mm (a helper's sweep).
TEST(TrackPathTest, TheClearanceIsTheScenariosConstraints) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_sphere"));
  scenario.solver.manipulability = false;
  scenario.solver.max_time_ms = 1e5;  // the iterations decide
  const ScenarioInstance instance = InstantiateScenario(scenario);
  auto without = CreateSolver("hqp");
  without->Setup(instance.model, instance.rcm, instance.scenario.solver);  // the paper's stack
  const TrackResult tracked = TrackPath(*without, instance);
  EXPECT_TRUE(tracked.summary.has_clearance);
  EXPECT_GT(tracked.summary.clearance_violations, 0);
  auto held = CreateSolver("hqp");
  SetupForScenario(*held, instance, instance.scenario.solver);
  const TrackResult kept = TrackPath(*held, instance);
  EXPECT_EQ(kept.summary.clearance_violations, 0);
  for (const PointRecord& p : kept.points) {
    EXPECT_TRUE(std::isfinite(p.min_clearance_m)) << "point " << p.index;
  }
}

}  // namespace
}  // namespace rcmik
