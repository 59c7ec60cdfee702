// The real-time path of the differential solvers: once Setup has run, Step
// (one control cycle) and Solve (one path point, also from a carried
// OptimisationState) do not touch the heap; nor
// does the seed predictor of `seeding: predicted` once constructed.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/seed_predictor.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/data_files.h"

namespace rcmik {
namespace {

class DifferentialSolver : public ::testing::TestWithParam<std::string> {};

TEST_P(DifferentialSolver, StepAndSolveDoNotAllocate) {
  for (const char* name : {"kc1_helix_rcm", "kc2_lissajous"}) {
    Scenario scenario =
        LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + std::string(name) + ".yaml");
    const ScenarioInstance instance = InstantiateScenario(scenario, 5);
    auto solver = CreateSolver(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    VectorX qdot(instance.model.num_joints());
    SolveResult result;
    solver->Solve(instance.path[0], scenario.q0, result);  // sizes result.q, warms up
    const VectorX seed = result.q;

    // Phase 2's state carried from point to point (TrackPath), its curvature
    // model included (hqp3), from the result itself and from a copy.
    OptimisationState carried = result.optimisation;

    testing::AllocationCounter counter;
    for (int i = 1; i < 5; ++i) {
      solver->Step(instance.path[i], seed, qdot);
      solver->Solve(instance.path[i], seed, result);
      solver->Solve(instance.path[i], seed, result, &result.optimisation);
      solver->Solve(instance.path[i], seed, result, &carried);
      carried = result.optimisation;
    }
    EXPECT_EQ(counter.Stop(), 0) << name;
    EXPECT_TRUE(result.q.allFinite());
  }
}

// The corner escape (solver.h) allocates nothing either: a point of
// tests/data/random16_helix_rcm.yaml whose first correction stalls at the
// joint limits (limit_escape_test), solved again from the same seed.
TEST_P(DifferentialSolver, TheCornerEscapeDoesNotAllocate) {
  Scenario scenario = LoadScenario(testing::ScenarioFile("test/random16_helix_rcm"));
  scenario.solver.max_time_ms = 1e4;  // the iterations decide, not the machine's load
  const ScenarioInstance instance = InstantiateScenario(scenario);
  auto solver = CreateSolver(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  SolveResult result;
  VectorX seed = scenario.q0;
  std::size_t corner = 0;  // the first point the escape converged
  for (std::size_t i = 0; i < instance.path.size() && corner == 0; ++i) {
    solver->Solve(instance.path[i], seed, result, i == 0 ? nullptr : &result.optimisation);
    if (std::string(result.message).find("moved off the joint limits") != std::string::npos) {
      corner = i;
    } else if (result.status == SolveStatus::kConverged) {
      seed = result.q;
    }
  }
  if (corner == 0) GTEST_SKIP() << GetParam() << " took no escape on this path";
  const OptimisationState carried = result.optimisation;
  testing::AllocationCounter counter;
  solver->Solve(instance.path[corner], seed, result);
  solver->Solve(instance.path[corner], seed, result, &carried);
  EXPECT_EQ(counter.Stop(), 0);
  EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
}

// Nor the RCM's third row past the shaft's end (rcm_task.h), where the
// levels' row counts change with q: the conflict of
// tests/data/random12_conflict_rcm.yaml, whose points the strict solvers
// end with the trocar at w1_link (shaft_fraction 1 by forward kinematics;
// wqp trades the RCM for the pose and ends them with the trocar on the
// segment, 0.29 m off the shaft).
TEST_P(DifferentialSolver, TheRowsPastTheShaftsEndDoNotAllocate) {
  Scenario scenario = LoadScenario(testing::ScenarioFile("test/random12_conflict_rcm"));
  scenario.solver.max_time_ms = 1e4;  // the iterations decide
  const ScenarioInstance instance = InstantiateScenario(scenario, 4);
  auto solver = CreateSolver(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  SolveResult result;
  solver->Solve(instance.path[0], scenario.q0, result);
  testing::AllocationCounter counter;
  for (int i = 1; i < 4; ++i) solver->Solve(instance.path[i], scenario.q0, result);
  EXPECT_EQ(counter.Stop(), 0);
  Data data(instance.model);
  ForwardKinematics(instance.model, data, result.q);
  RcmState rcm(instance.model);
  ASSERT_TRUE(ComputeRcm(instance.model, data, *instance.rcm, rcm));
  if (solver->strict_priorities()) {
    EXPECT_NEAR(rcm.shaft_fraction, 1.0, 1e-6) << GetParam() << ": " << result.message;
  }
}

// The same with a task stack of its own: a position task below the RCM, a
// distance constraint on the shaft and a moving trocar.
TEST(StackedQp, StepAndSolveDoNotAllocateWithConstraintsAndAMovingTrocar) {
  Scenario scenario = LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/kc1_helix_rcm.yaml");
  scenario.rcm->motion = TrocarMotion{Vector3(0.0, 0.0, 0.002), 10.0};
  TaskSpec rcm, position, manipulability, clearance;
  rcm.type = "rcm";
  position.type = "position";
  manipulability.type = "manipulability";
  clearance.type = "distance";
  clearance.frame = "interface_link";
  clearance.segment_end = "pitch_link";
  clearance.plane = HalfSpace{Vector3(0.0, 0.0, 0.1), Vector3::UnitZ()};
  scenario.tasks = {{rcm}, {position, manipulability}};
  scenario.constraints = {clearance};
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  for (const char* name : {"hqp", "wqp"}) {
    auto solver = CreateSolver(name);
    SetupForScenario(*solver, instance, instance.scenario.solver);
    VectorX qdot(instance.model.num_joints());
    SolveResult result;
    solver->Solve(instance.path[0], scenario.q0, result);
    const VectorX seed = result.q;
    testing::AllocationCounter counter;
    for (int i = 1; i < 5; ++i) {
      solver->SetTrocar(scenario.rcm->TrocarAt(i));
      solver->Step(instance.path[i], seed, qdot);
      solver->Solve(instance.path[i], seed, result);
    }
    EXPECT_EQ(counter.Stop(), 0) << name;
    EXPECT_TRUE(result.q.allFinite());
  }
}

// `seeding: predicted` runs the predictor between solves, on the same path.
TEST(SeedPredictor, PredictDoesNotAllocate) {
  for (const char* name : {"kc2_helix_rcm", "kc2_helix_breathing", "panda_wrist_lissajous"}) {
    Scenario scenario =
        LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + std::string(name) + ".yaml");
    const ScenarioInstance instance = InstantiateScenario(scenario, 5);
    auto solver = CreateSolver("hqp");
    SetupForScenario(*solver, instance, instance.scenario.solver);
    SeedPredictor predictor(solver->problem());
    const VectorX start = StartConfiguration(instance);
    const VectorX previous = start + VectorX::Constant(start.size(), 1e-3);
    VectorX seed(start.size());
    const std::optional<RcmSpec>& rcm = instance.scenario.rcm;
    testing::AllocationCounter counter;
    for (int i = 0; i < 5; ++i) {
      if (rcm && rcm->motion) predictor.SetTrocar(rcm->TrocarAt(i));
      predictor.Predict(instance.path[i], previous, start, seed);
    }
    EXPECT_EQ(counter.Stop(), 0) << name;
    EXPECT_TRUE(seed.allFinite()) << name;
    EXPECT_NE(seed, start) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, DifferentialSolver,
                         ::testing::Values("hqp", "hqp3", "wqp", "nsp"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace rcmik
