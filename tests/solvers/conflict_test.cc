// The top priority holds under conflict (issue 10 item 4): on
// kc1_conflict_rcm (KC-1 through the trocar with R_up, an orientation its
// wrist cannot reach there), no point can meet both the RCM and the pose. The
// strict solvers (hqp, hqp3, nsp) must return every point with the RCM within
// rcm_error_max, the pose as close as the RCM allows, and a status that says
// the point did not converge. The weighted wqp is the negative control: it
// trades RCM error for pose error, so the same check must fail for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "rcmik/kinematics/data.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/data_files.h"
#include "tests/support/shaft_distance.h"

namespace rcmik {
namespace {

constexpr int kPathPoints = 8;
// An iteration budget decides, not the machine's load.
constexpr double kTimeBudgetMs = 1e4;
constexpr int kMaxIterations = 3000;
// The smallest pose error a point of this scenario can have with the RCM
// held (measured: 0.11-0.19 for every strict solver); far above max_error.
constexpr double kMinConflictPoseError = 0.05;
// wqp keeps 10-80 mm of RCM error on these points: 1000 tolerances and more.
constexpr double kWeightedRcmErrorFactor = 100.0;

ScenarioInstance ConflictScenario(bool manipulability,
                                  const std::string& name = "kc1_conflict_rcm") {
  Scenario scenario = LoadScenario(testing::ScenarioFile(name));
  scenario.solver.manipulability = manipulability;
  scenario.solver.max_time_ms = kTimeBudgetMs;
  scenario.solver.max_iterations = kMaxIterations;
  return InstantiateScenario(scenario, kPathPoints);
}

TrackResult Track(const std::string& solver_name, const ScenarioInstance& instance) {
  auto solver = CreateSolver(solver_name);
  SetupForScenario(*solver, instance, instance.scenario.solver);  // with the scenario's stack
  return TrackPath(*solver, instance);
}

class StrictSolver : public ::testing::TestWithParam<std::string> {};

TEST_P(StrictSolver, HoldsTheRcmAndReportsTheConflict) {
  for (bool manipulability : {false, true}) {
    const ScenarioInstance instance = ConflictScenario(manipulability);
    const SolverSettings& s = instance.scenario.solver;
    const TrackResult result = Track(GetParam(), instance);
    ASSERT_EQ(result.points.size(), static_cast<std::size_t>(kPathPoints));
    for (const PointRecord& p : result.points) {
      const std::string where = GetParam() + " manipulability " + (manipulability ? "on" : "off") +
                                " point " + std::to_string(p.index) + " (" +
                                std::string(ToString(p.status)) + ")";
      EXPECT_NE(p.status, SolveStatus::kConverged) << where;
      EXPECT_NE(p.status, SolveStatus::kFallback) << where;
      EXPECT_LT(p.rcm_error_m, s.rcm_error_max) << where;
      EXPECT_GT(p.pose_error, kMinConflictPoseError) << where;
    }
  }
}

// The conflict's points under a pose tolerance the RCM allows (max_error
// 0.3 against the 0.11-0.19 reachable): every point converges, the RCM held.
// nsp had ended every one `stalled` at pose errors 0.12-0.18, its RCM 1e-9 m:
// the hold steps after its stall had met the tolerances, and no check
// followed them (a helper's sweep).
TEST_P(StrictSolver, APoseToleranceTheRcmAllowsConverges) {
  for (bool manipulability : {false, true}) {
    ScenarioInstance instance = ConflictScenario(manipulability);
    instance.scenario.solver.max_error = 0.3;
    const TrackResult result = Track(GetParam(), instance);
    for (const PointRecord& p : result.points) {
      EXPECT_EQ(p.status, SolveStatus::kConverged)
          << GetParam() << " manipulability " << (manipulability ? "on" : "off") << " point "
          << p.index << ": " << ToString(p.status) << ", pose error " << p.pose_error;
      EXPECT_LT(p.rcm_error_m, instance.scenario.solver.rcm_error_max);
    }
  }
}

// A trocar that moves faster than the step cap lets the joints follow: the
// RCM's correction takes some 50 steps, during which the pose drifts, and
// the pose's as many after it. hqp and hqp3 converge every point (7 of 20
// before: the stall window had measured the pose's progress from its error
// before the drift), nsp all but at most one, with the RCM held at each.
TEST_P(StrictSolver, ARcmCatchingUpWithItsTrocarIsProgress) {
  const ScenarioInstance instance = InstantiateScenario(
      LoadScenario(std::string(RCMIK_TEST_DATA_DIR) + "/kc2_breathing_step_cap.yaml"), 20);
  const TrackResult result = Track(GetParam(), instance);
  int converged = 0;
  for (const PointRecord& p : result.points) {
    converged += p.status == SolveStatus::kConverged ? 1 : 0;
    EXPECT_LT(p.rcm_error_m, instance.scenario.solver.rcm_error_max) << "point " << p.index;
  }
  EXPECT_GE(converged, GetParam() == "nsp" ? 19 : 20);
}

// The same guard under a tight RCM tolerance, where the pose can be met: a
// step's second-order RCM excursion does not shrink with the tolerance, and
// a band of 10 tolerances (1e-8 m) cut every pose step to nothing (5 of 20
// kc1_helix_rcm points converged at 1e-9 m). Every point converges now, and
// the RCM holds to that tolerance by forward kinematics (Solve's check).
TEST_P(StrictSolver, ConvergesUnderATightRcmTolerance) {
  Scenario scenario = LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/kc1_helix_rcm.yaml");
  scenario.solver.max_time_ms = kTimeBudgetMs;
  scenario.solver.rcm_error_max = 1e-9;
  const ScenarioInstance instance = InstantiateScenario(scenario, 20);
  const TrackResult result = Track(GetParam(), instance);
  EXPECT_EQ(result.summary.converged, result.summary.points) << GetParam();
  EXPECT_LT(result.summary.max_rcm_error_m, 1e-9) << GetParam();
}

// The same conflict with the stack reversed, [[pose], [rcm]]: now the pose is
// the top level and holds at every point, the RCM giving way. nsp had lost
// the pose (0.02-0.21) too: the guard's top step was its first round clamped
// to the bounds, not saturated for the top level alone (a helper's sweep).
TEST_P(StrictSolver, AReversedStackHoldsItsTopLevel) {
  Scenario scenario =
      LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/kc1_conflict_rcm.yaml");
  scenario.solver.manipulability = false;
  scenario.solver.max_time_ms = kTimeBudgetMs;
  scenario.solver.max_iterations = kMaxIterations;
  TaskSpec pose, rcm;
  pose.type = "pose";
  rcm.type = "rcm";
  scenario.tasks = {{pose}, {rcm}};
  const ScenarioInstance instance = InstantiateScenario(scenario, kPathPoints);
  const TrackResult result = Track(GetParam(), instance);
  for (const PointRecord& p : result.points) {
    EXPECT_LT(p.pose_error, scenario.solver.max_error) << GetParam() << " point " << p.index;
    EXPECT_NE(p.status, SolveStatus::kConverged) << GetParam() << " point " << p.index;
  }
}

// A level whose rows a lower one repeats, [[rcm], [axis], [pose]] (the pose
// holds the axis's rows), every point reachable: the guard cuts the pose
// level's share while the axis is far off, and that level's stagnation is
// no conflict with the top. nsp stalled every point with the axis 0.6 rad
// off: the drift rule had stopped there (tests/data/iiwa_rcm_axis_pose.yaml).
TEST_P(StrictSolver, ALevelThatALowerOneRepeatsConverges) {
  Scenario scenario = LoadScenario(std::string(RCMIK_TEST_DATA_DIR) + "/iiwa_rcm_axis_pose.yaml");
  scenario.solver.max_time_ms = kTimeBudgetMs;
  for (bool manipulability : {false, true}) {
    scenario.solver.manipulability = manipulability;
    const TrackResult result = Track(GetParam(), InstantiateScenario(scenario, 10));
    EXPECT_EQ(result.summary.converged, 10) << GetParam() << " manipulability " << manipulability;
  }
}

// Four levels on the same file, [[rcm], [position], [axis], [pose,
// manipulability]]: the position holds at every point. nsp had lost it by up
// to 6 cm: an unconverged point's hold of the upper levels took steps that
// lowered the largest of their ratios, the axis's, and dragged the met
// position with them (a helper's sweep).
TEST_P(StrictSolver, TheHoldOfTheUpperLevelsKeepsEachOfThem) {
  Scenario scenario = LoadScenario(std::string(RCMIK_TEST_DATA_DIR) + "/iiwa_rcm_axis_pose.yaml");
  scenario.solver.max_time_ms = kTimeBudgetMs;
  TaskSpec rcm, position, axis, pose, manipulability;
  rcm.type = "rcm";
  position.type = "position";
  axis.type = "axis";
  pose.type = "pose";
  manipulability.type = "manipulability";
  scenario.tasks = {{rcm}, {position}, {axis}, {pose, manipulability}};
  const ScenarioInstance instance = InstantiateScenario(scenario, 6);
  const TrackResult result = Track(GetParam(), instance);
  Data data(instance.model);
  for (const PointRecord& p : result.points) {
    ForwardKinematics(instance.model, data, p.q);
    const Vector3 tip =
        data.X_BF[static_cast<std::size_t>(instance.model.tip_frame())].translation();
    EXPECT_LT((tip - instance.path[static_cast<std::size_t>(p.index)].translation()).norm(),
              2.0 * scenario.solver.max_error)
        << GetParam() << " point " << p.index;
    EXPECT_LT(p.rcm_error_m, scenario.solver.rcm_error_max) << GetParam() << " point " << p.index;
  }
}

// Following the pose would pull the shaft out until its line alone passes
// the trocar (tests/data/random11_conflict_rcm.yaml, a random 7-joint arm):
// the strict solvers hold the shaft itself over it (the RCM error is the
// trocar's distance to the segment between the shaft frames). With the
// error measured to the line (eq. 17), hqp had reported every point
// `converged` with the trocar 0.8-0.9 shaft lengths past w1_link.
TEST_P(StrictSolver, HoldsTheShaftNotOnlyItsLineOverTheTrocar) {
  const ScenarioInstance instance = ConflictScenario(false, "test/random11_conflict_rcm");
  const TrackResult result = Track(GetParam(), instance);
  ASSERT_EQ(result.points.size(), static_cast<std::size_t>(kPathPoints));
  for (const PointRecord& p : result.points) {
    const std::string where = GetParam() + " point " + std::to_string(p.index);
    EXPECT_NE(p.status, SolveStatus::kConverged) << where;
    EXPECT_LT(p.rcm_error_m, instance.scenario.solver.rcm_error_max) << where;
    EXPECT_LE(p.shaft_fraction, 1.0 + 1e-4) << where;
  }
}

// Past the shaft's end (tests/data/random12_conflict_rcm.yaml, a random
// 12-joint arm): the pose pulls the shaft out until the trocar lies past
// w1_link, where the rcm task's two rows leave one direction of
// p_trocar - p_end free to first order. hqp and hqp3 had ended 16 of the
// 40 points with the trocar up to 21.7 mm off the shaft, nsp 2 (78 mm);
// with the third row there (rcm_task.h) every point keeps it, by forward
// kinematics, with the optimisation off and on.
TEST_P(StrictSolver, HoldsTheShaftsEndOverTheTrocar) {
  Scenario scenario = LoadScenario(testing::ScenarioFile("test/random12_conflict_rcm"));
  scenario.solver.max_time_ms = kTimeBudgetMs;
  scenario.solver.max_iterations = kMaxIterations;
  for (bool manipulability : {false, true}) {
    scenario.solver.manipulability = manipulability;
    const ScenarioInstance instance = InstantiateScenario(scenario);
    const TrackResult result = Track(GetParam(), instance);
    ASSERT_EQ(result.points.size(), 40u);
    for (const PointRecord& p : result.points) {
      const std::string where = GetParam() + " manipulability " + (manipulability ? "on" : "off") +
                                " point " + std::to_string(p.index);
      EXPECT_NE(p.status, SolveStatus::kConverged) << where;
      EXPECT_LT(testing::TrocarToShaftSegment(instance.model, *instance.rcm, p.q),
                scenario.solver.rcm_error_max)
          << where;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Conflict, StrictSolver, ::testing::Values("hqp", "hqp3", "nsp"));

// Whatever a solver returns there, a point it calls converged or fallback has
// the trocar on the shaft segment by forward kinematics (ipopt and
// hqp_restart had called all of them converged, the trocar past w1_link).
class EverySolver : public ::testing::TestWithParam<std::string> {};

TEST_P(EverySolver, MeetsTheRcmOnlyWithTheTrocarOnTheShaft) {
  ScenarioInstance instance = ConflictScenario(false, "test/random11_conflict_rcm");
  instance.scenario.solver.max_time_ms = 20.0;  // a restart wrapper stops on its clock
  const TrackResult result = Track(GetParam(), instance);
  for (const PointRecord& p : result.points) {
    if (p.status != SolveStatus::kConverged && p.status != SolveStatus::kFallback) continue;
    EXPECT_LT(testing::TrocarToShaftSegment(instance.model, *instance.rcm, p.q),
              instance.scenario.solver.rcm_error_max)
        << GetParam() << " point " << p.index;
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, EverySolver, ::testing::ValuesIn(SolverNames()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;
                           std::replace(name.begin(), name.end(), ':', '_');
                           return name;
                         });

TEST(WeightedSolver, TradesTheRcmForThePoseUnderConflict) {
  const ScenarioInstance instance = ConflictScenario(false);
  const TrackResult result = Track("wqp", instance);
  double max_rcm_error = 0.0;
  for (const PointRecord& p : result.points) {
    EXPECT_NE(p.status, SolveStatus::kConverged) << "point " << p.index;
    max_rcm_error = std::max(max_rcm_error, p.rcm_error_m);
  }
  // The check the strict solvers pass fails here: the control can fail.
  EXPECT_GT(max_rcm_error, kWeightedRcmErrorFactor * instance.scenario.solver.rcm_error_max);
}

}  // namespace
}  // namespace rcmik
