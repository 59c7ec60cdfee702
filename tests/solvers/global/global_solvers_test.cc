// Restarts and racing (rcmik/solvers/global/global_solvers.h, issue 15 item 4):
// a restart converges where the single solve from the seed stops in a local
// minimum; a race returns a converged answer whichever member wins, and stops
// at its budget; with an iteration budget deciding (max_time_ms large) the
// answers are reproducible; statuses are honest; a race's Solve does not
// allocate once set up.
#include "rcmik/solvers/global/global_solvers.h"

#include <gtest/gtest.h>

#include <chrono>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/joint_sampler.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/data_files.h"
#include "tests/support/require_solver.h"

namespace rcmik {
namespace {

constexpr double kNoClock = 1e6;  // ms: the iteration budget decides

ScenarioInstance Load(const std::string& name, int points = 1) {
  return InstantiateScenario(LoadScenario(testing::ScenarioFile(name)), points);
}

SolverSettings IkSettings(double max_time_ms, int max_iterations) {
  SolverSettings s;
  s.manipulability = false;
  s.max_time_ms = max_time_ms;
  s.max_iterations = max_iterations;
  return s;
}

// Reachable targets: forward kinematics of seeded random configurations.
std::vector<Pose> RandomTargets(const Model& model, int count, std::uint32_t seed) {
  JointSampler sampler(model, seed);
  Data data(model);
  std::vector<Pose> targets;
  for (int i = 0; i < count; ++i) {
    ForwardKinematics(model, data, sampler.Next());
    targets.push_back(data.X_BF[static_cast<std::size_t>(model.tip_frame())]);
  }
  return targets;
}

// KC-2's RCM helix asks R_up at its first point; from q0 (near R_down) the
// differential solvers stop in a local minimum at the joint_4 and yaw limits
// (data/scenarios/kc2_helix_rcm.yaml). hqp alone fails there; hqp_restart
// converges from a sampled configuration.
TEST(Restart, ConvergesWhereTheSingleSolveFails) {
  const ScenarioInstance instance = Load("kc2_helix_rcm");
  const SolverSettings settings = IkSettings(kNoClock, 20000);
  auto single = CreateSolver("hqp");
  single->Setup(instance.model, instance.rcm, settings);
  SolveResult result;
  single->Solve(instance.path[0], instance.scenario.q0, result);
  ASSERT_NE(result.status, SolveStatus::kConverged) << "the case no longer needs a restart";

  auto restart = CreateSolver("hqp_restart");
  restart->Setup(instance.model, instance.rcm, settings);
  restart->Solve(instance.path[0], instance.scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
  EXPECT_LT(result.pose_error, settings.max_error);
  EXPECT_LT(result.rcm_error, settings.rcm_error_max);
  EXPECT_GE(LastRestarts(*restart), 1);
}

TEST(Restart, ConvergedFromTheSeedNeedsNoRestart) {
  const ScenarioInstance instance = Load("kc1_lissajous");
  auto restart = CreateSolver("restart:nsp");
  restart->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 10000));
  SolveResult result;
  restart->Solve(instance.path[0], instance.scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kConverged);
  EXPECT_EQ(LastRestarts(*restart), 0);
  EXPECT_EQ(restart->name(), "restart:nsp");
}

// A seed that meets every tolerance, a clock that ends ceres' optimisation
// of m from it: that attempt is an answer (it keeps its status), and no
// restart replaces it with one on another branch (ceres_restart had jumped
// 4 rad at every such solve, to m 0.30 from 0.55; a helper's sweep).
TEST(Restart, AnAttemptWithinTheTolerancesEndsTheRestarts) {
  RCMIK_REQUIRE_SOLVER("ceres");
  const ScenarioInstance instance = Load("kc2_helix_rcm");
  const Model& model = instance.model;
  const VectorX& q0 = instance.scenario.q0;
  Data data(model);
  ForwardKinematics(model, data, q0);
  const Pose target = data.X_BF[static_cast<std::size_t>(model.tip_frame())];
  RcmGeometry rcm = *instance.rcm;  // the trocar halfway along the shaft at q0
  rcm.p_trocar_B = 0.5 * (data.X_BF[static_cast<std::size_t>(rcm.pre_frame)].translation() +
                          data.X_BF[static_cast<std::size_t>(rcm.post_frame)].translation());
  for (const double budget_ms : {0.02, 0.1, 0.5}) {
    SolverSettings settings;  // manipulability on
    settings.max_time_ms = budget_ms;
    auto restart = CreateSolver("ceres_restart");
    restart->Setup(model, rcm, settings);
    SolveResult result;
    restart->Solve(target, q0, result);
    const std::string where = std::to_string(budget_ms) +
                              " ms: " + std::string(ToString(result.status)) + ", " +
                              result.message;
    EXPECT_EQ(LastRestarts(*restart), 0) << where;
    EXPECT_LT(result.pose_error, settings.max_error) << where;
    EXPECT_LT(result.rcm_error, settings.rcm_error_max) << where;
  }
}

// An unreachable target (10 m away): the budget that ends the restarts is
// the status, never `converged`.
TEST(Restart, UnreachableTargetEndsWithTheBudget) {
  const ScenarioInstance instance = Load("kc1_lissajous");
  Pose far = instance.path[0];
  far.translation() += Vector3(10.0, 0.0, 0.0);
  SolveResult result;

  auto by_iterations = CreateSolver("hqp_restart");
  by_iterations->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 300));
  by_iterations->Solve(far, instance.scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kMaxIterations);
  EXPECT_GE(LastRestarts(*by_iterations), 1);

  auto by_time = CreateSolver("hqp_restart");
  by_time->Setup(instance.model, instance.rcm, IkSettings(2.0, 1000000));
  by_time->Solve(far, instance.scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kTimeBudget);
  EXPECT_LT(result.solve_time_us, 2000.0 + 50000.0);  // the budget plus scheduling slack
}

// The attempts share the wrapper's iteration budget: each gets what the
// ones before left, so the sum stays within max_iterations (plus the
// differential solvers' RCM hold, twice kHoldSteps). Each attempt had the
// whole budget, and the last one took the sum past it: hqp_restart 1060,
// ceres_restart up to 1218 of 1000 (a helper's hostile inputs).
TEST(Restart, TheAttemptsShareTheIterationBudget) {
  const ScenarioInstance instance = Load("kc1_lissajous");
  Pose far = instance.path[0];
  far.translation() += Vector3(5.0, 0.0, 0.0);
  for (const std::string name : {"hqp_restart", "restart:nsp", "ceres_restart", "nlopt_restart"}) {
    if (name == "ceres_restart" && !SolverAvailable("ceres")) continue;
    if (name == "nlopt_restart" && !SolverAvailable("nlopt")) continue;
    for (const int budget : {300, 1000}) {
      auto restart = CreateSolver(name);
      restart->Setup(instance.model, instance.rcm, IkSettings(kNoClock, budget));
      SolveResult result;
      restart->Solve(far, instance.scenario.q0, result);
      EXPECT_EQ(result.status, SolveStatus::kMaxIterations) << name;
      // The NLP backends' first attempt may take the whole budget here.
      if (name == "hqp_restart" || name == "restart:nsp") {
        EXPECT_GE(LastRestarts(*restart), 1) << name;
      }
      EXPECT_LE(result.iterations, budget + 2 * IkSolver::kHoldSteps) << name << ", " << budget;
    }
  }
}

// No attempt converges (a position 1.1 m away, beyond reach): the one
// returned is the closest by the stack's own error ratios. Ranked by the
// full pose error, which counts the orientation a position stack leaves
// free, restart:wqp returned an attempt farther from the position than the
// single solve from the seed, its first attempt (0.0786 against 0.0770 m;
// a helper's sweep found the same with a distance constraint crossed).
TEST(Restart, TheClosestAttemptIsRankedByTheStacksTasks) {
  const ScenarioInstance instance = Load("kc1_helix_rcm");
  const SolverSettings settings = IkSettings(kNoClock, 600);
  const Model& model = instance.model;
  const TaskBuildContext context{model, "interface_link", "pitch_link"};
  const std::optional<Stack> stack = StackFromYaml("[[rcm], [position]]", "", context, settings,
                                                   StackLayout::kTwoLevel, "test", "test");
  ASSERT_TRUE(stack.has_value());
  Data data(model);
  ForwardKinematics(model, data, instance.scenario.q0);
  Pose far = data.X_BF[static_cast<std::size_t>(model.tip_frame())];
  far.translation() += Vector3(0.5, 0.1, 1.0);
  const auto distance = [&](const VectorX& q) {
    ForwardKinematics(model, data, q);
    return (data.X_BF[static_cast<std::size_t>(model.tip_frame())].translation() -
            far.translation())
        .norm();
  };
  for (const char* base : {"hqp", "wqp"}) {
    SCOPED_TRACE(base);
    auto single = CreateSolver(base);
    single->Setup(model, instance.rcm, settings, stack);
    SolveResult alone;
    single->Solve(far, instance.scenario.q0, alone);
    auto restart = CreateSolver(std::string("restart:") + base);
    restart->Setup(model, instance.rcm, settings, stack);
    SolveResult result;
    restart->Solve(far, instance.scenario.q0, result);
    ASSERT_EQ(result.status, SolveStatus::kMaxIterations) << result.message;
    EXPECT_GE(LastRestarts(*restart), 1);
    EXPECT_LE(restart->evaluation().error_ratio(), single->evaluation().error_ratio());
    EXPECT_LE(distance(result.q), distance(alone.q));
  }
}

// An attempt through an obstacle loses to one that keeps clear, however
// far the latter's pose: ranked by the largest error ratio alone, a race
// and nlopt_restart had returned a tip 0.39 m through a plane (a helper's
// sweep; restart:nlopt here 5 cm before the fix). (Not restart:ipopt here: within 600 iterations
// each of its attempts ends through the plane, docs/nlp_solvers.md.)
TEST(Restart, AnAttemptThroughAnObstacleLosesToOneThatKeepsClear) {
  const ScenarioInstance instance = Load("kc1_lissajous");
  const SolverSettings settings = IkSettings(kNoClock, 600);
  const Model& model = instance.model;
  const TaskBuildContext context{model, "", ""};
  const std::optional<Stack> stack = StackFromYaml(
      "[[pose]]",
      "[{type: distance, frame: link_ee, plane: {point: [0, 0, 0], normal: [0, 0, 1]}, min: 0.01}]",
      context, settings, StackLayout::kTwoLevel, "test", "test");
  ASSERT_TRUE(stack.has_value());
  // The sweep's target, beyond the plane: no attempt converges.
  Pose below = Pose::Identity();
  below.linear() = Eigen::Quaterniond(0.7943114111938554, 0.4002738117305264, 0.456999224661954,
                                      -0.0014022654220388904)
                       .normalized()
                       .toRotationMatrix();
  below.translation() = Vector3(0.5124661790522719, -0.07061797506972091, -0.7760932324163223);
  const VectorX seed = NominalConfiguration(model);
  for (const char* base : {"hqp", "nlopt"}) {
    SCOPED_TRACE(base);
    if (!SolverAvailable(base)) continue;  // an optional backend
    auto restart = CreateSolver(std::string("restart:") + base);
    restart->Setup(model, std::nullopt, settings, stack);
    SolveResult result;
    restart->Solve(below, seed, result);
    EXPECT_NE(result.status, SolveStatus::kConverged);
    // The least violating attempt is returned: within tolerance of the
    // plane in the Release build, 0.31 mm through it under the sanitizers'
    // rounding (every attempt of restart:nlopt ended a little through it
    // there); by the error ratio alone 5.3 cm through.
    EXPECT_GE(result.min_clearance, -1e-3) << result.message;
  }
}

TEST(Restart, ReproducibleWithAnIterationBudget) {
  RCMIK_REQUIRE_SOLVER("race_distance");
  const ScenarioInstance instance = Load("kc2_lissajous");
  const std::vector<Pose> targets = RandomTargets(instance.model, 6, 7);
  const VectorX seed = NominalConfiguration(instance.model);
  for (const char* name : {"hqp_restart", "race_distance"}) {
    auto a = CreateSolver(name);
    auto b = CreateSolver(name);
    a->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 600));
    b->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 600));
    SolveResult ra, rb;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      a->Solve(targets[t], seed, ra);
      b->Solve(targets[t], seed, rb);
      SCOPED_TRACE(std::string(name) + ", target " + std::to_string(t));
      EXPECT_EQ(ra.status, rb.status);
      EXPECT_EQ(LastRestarts(*a), LastRestarts(*b));
      EXPECT_EQ(ra.q, rb.q);  // bit for bit
      // Solving again with the same instance gives the same answer up to
      // the base solver's warm-started internals (bit-identical only from
      // a fresh instance).
      a->Solve(targets[t], seed, rb);
      EXPECT_EQ(ra.status, rb.status);
      EXPECT_LT((ra.q - rb.q).norm(), 1e-6);
    }
  }
}

TEST(Race, ReturnsAConvergedAnswer) {
  RCMIK_REQUIRE_SOLVER("race");
  const ScenarioInstance instance = Load("panda_wrist_lissajous");
  const std::vector<Pose> targets = RandomTargets(instance.model, 8, 11);
  const VectorX seed = NominalConfiguration(instance.model);
  auto race = CreateSolver("race");
  race->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 10000));
  const auto& r = dynamic_cast<const RaceSolver&>(*race);
  ASSERT_GE(r.num_members(), 2);
  SolveResult result;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    race->Solve(targets[t], seed, result);
    SCOPED_TRACE("target " + std::to_string(t));
    EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
    EXPECT_LT(result.pose_error, 1e-5);
    EXPECT_GE(r.winner(), 0);
    EXPECT_LT(r.winner(), r.num_members());
  }
}

// One member cannot meet the target from the seed without restarts, the
// other may: whichever finishes first with an answer wins, and that answer
// is converged.
TEST(Race, WinnerIsWhicheverMemberConverges) {
  RCMIK_REQUIRE_SOLVER("nlopt");
  const ScenarioInstance instance = Load("kc2_helix_rcm");
  auto race = CreateSolver("race:hqp+nlopt");
  race->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 20000));
  SolveResult result;
  race->Solve(instance.path[0], instance.scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
  EXPECT_LT(result.rcm_error, 1e-5);
  EXPECT_GE(dynamic_cast<const RaceSolver&>(*race).winner(), 0);
}

TEST(Race, StopsAtItsBudgetOnAnUnreachableTarget) {
  RCMIK_REQUIRE_SOLVER("race");
  const ScenarioInstance instance = Load("kc1_lissajous");
  Pose far = instance.path[0];
  far.translation() += Vector3(10.0, 0.0, 0.0);
  auto race = CreateSolver("race");
  race->Setup(instance.model, instance.rcm, IkSettings(3.0, 1000000));
  SolveResult result;
  for (int k = 0; k < 3; ++k) {
    race->Solve(far, instance.scenario.q0, result);
    EXPECT_EQ(result.status, SolveStatus::kTimeBudget);
    EXPECT_LT(result.solve_time_us, 3000.0 + 50000.0);
    EXPECT_EQ(dynamic_cast<const RaceSolver&>(*race).winner(), -1);
  }
}

// A member that cannot take the stack sits the race out: race:ceres+hqp on
// a stack with a distance constraint (ceres takes no inequalities) races
// hqp alone, and its answer keeps the plane; a race none of whose members
// takes the stack is refused with each member's objection. Before, the
// first objection refused every race with a ceres member (found by a sweep).
TEST(Race, AMemberThatCannotTakeTheStackSitsOut) {
  RCMIK_REQUIRE_SOLVER("ceres");
  Scenario scenario = LoadScenario(testing::ScenarioFile("kc2_helix_tissue_plane"));
  scenario.solver = IkSettings(kNoClock, 20000);
  const ScenarioInstance instance = InstantiateScenario(scenario, 20);
  const std::optional<Stack> stack = ScenarioStack(instance, StackLayout::kTwoLevel);
  ASSERT_TRUE(stack && !stack->constraints.empty());
  auto race = CreateSolver("race:ceres+hqp");
  race->Setup(instance.model, instance.rcm, instance.scenario.solver, stack);
  Data data(instance.model);
  SolveResult result;
  // Point 19 of the 20 lies above the plane: reachable.
  race->Solve(instance.path[19], instance.scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
  EXPECT_EQ(dynamic_cast<const RaceSolver&>(*race).winner(), 1);  // hqp, the one racing
  EXPECT_GE(result.min_clearance, -1e-5);

  auto none = CreateSolver("race:ceres+nsp");
  try {
    none->Setup(instance.model, instance.rcm, instance.scenario.solver, stack);
    ADD_FAILURE() << "race:ceres+nsp took a stack neither member takes";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no member of race:ceres+nsp takes the stack"), std::string::npos)
        << message;
    EXPECT_NE(message.find("null-space projection"), std::string::npos) << message;
  }
}

// The same for a refusal at Setup: on a 6-joint chain with an RCM the point
// NLP has 8 equality rows, which nlopt and ipopt refuse; race:ceres+nlopt
// races ceres alone, race:nlopt+ipopt is refused with both objections.
TEST(Race, AMemberThatRefusesAtSetupSitsOut) {
  RCMIK_REQUIRE_SOLVER("ceres");
  RCMIK_REQUIRE_SOLVER("nlopt");
  RCMIK_REQUIRE_SOLVER("ipopt");
  const Model model =
      Model::FromUrdfFile(std::string(RCMIK_DATA_DIR) + "/urdf/test_mixed.urdf", "base", "tip");
  const VectorX q0 = VectorX::Zero(model.num_joints());
  Data data(model);
  ForwardKinematics(model, data, q0);
  const Vector3 trocar = 0.5 * (data.X_BF[model.FrameIndex("l4")].translation() +
                                data.X_BF[model.FrameIndex("l6")].translation());
  const RcmGeometry rcm = RcmGeometry::FromLinks(model, "l4", "l6", trocar);
  const SolverSettings settings = IkSettings(kNoClock, 2000);
  auto race = CreateSolver("race:ceres+nlopt");
  race->Setup(model, rcm, settings);
  SolveResult result;
  race->Solve(data.X_BF[model.tip_frame()], q0, result);  // the tip where it is
  EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
  EXPECT_EQ(dynamic_cast<const RaceSolver&>(*race).winner(), 0);  // ceres
  auto none = CreateSolver("race:nlopt+ipopt");
  try {
    none->Setup(model, rcm, settings);
    ADD_FAILURE() << "race:nlopt+ipopt took a stack neither member takes";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no member of race:nlopt+ipopt takes the stack: nlopt: the chain has 6 "
                           "joints"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("; ipopt: the chain has 6 joints"), std::string::npos) << message;
  }
}

TEST(Race, ModesAndNames) {
  RCMIK_REQUIRE_SOLVER("race");
  RCMIK_REQUIRE_SOLVER("ipopt");
  EXPECT_EQ(CreateSolver("race")->name(), "race");
  EXPECT_EQ(CreateSolver("race_distance")->name(), "race_distance");
  EXPECT_EQ(CreateSolver("race:hqp+nsp")->name(), "race:hqp+nsp");
  EXPECT_THROW(CreateSolver("race:hqp"), InputError);  // one member
  EXPECT_THROW(CreateSolver("race:hqp+"), InputError);
  EXPECT_THROW(CreateSolver("race:ipopt+ipopt"), InputError);
  EXPECT_THROW(CreateSolver("restart:nope"), InputError);
  EXPECT_THROW(CreateSolver("restart:"), InputError);
}

// distance mode: the answer is at least as close to the seed as the speed
// mode's first answer (it is among the candidates of the first member).
TEST(Race, DistanceModeIsNoFartherThanTheFirstAnswer) {
  RCMIK_REQUIRE_SOLVER("race_distance");
  const ScenarioInstance instance = Load("xarm7_wrist3_lissajous");
  const std::vector<Pose> targets = RandomTargets(instance.model, 4, 3);
  const VectorX seed = NominalConfiguration(instance.model);
  auto first = CreateSolver("restart:nsp");
  auto best = CreateSolver("race_distance");
  first->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 3000));
  best->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 3000));
  SolveResult a, b;
  for (const Pose& target : targets) {
    first->Solve(target, seed, a);
    best->Solve(target, seed, b);
    if (a.status != SolveStatus::kConverged) continue;
    ASSERT_EQ(b.status, SolveStatus::kConverged);
    EXPECT_LE((b.q - seed).norm(), (a.q - seed).norm() + 1e-12);
  }
}

TEST(Race, SolveDoesNotAllocate) {
  const ScenarioInstance instance = Load("kc1_lissajous", 5);
  auto race = CreateSolver("race:hqp+nsp");
  race->Setup(instance.model, instance.rcm, IkSettings(kNoClock, 10000));
  SolveResult result;
  race->Solve(instance.path[0], instance.scenario.q0, result);  // sizes result.q
  const VectorX seed = result.q;
  testing::AllocationCounter counter;
  for (int i = 1; i < 5; ++i) race->Solve(instance.path[i], seed, result);
  EXPECT_EQ(counter.Stop(), 0);
  EXPECT_EQ(result.status, SolveStatus::kConverged);
}

}  // namespace
}  // namespace rcmik
