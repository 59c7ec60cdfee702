// The NLP backends (`ipopt`, `nlopt`, `ceres`) on the paper's scenarios, their
// agreement, and unreachable targets. Solvers are created directly (not from
// the registry) so that each backend is tested on its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/solvers/nlp/ceres_solver.h"
#include "rcmik/solvers/nlp/ipopt_solver.h"
#include "rcmik/solvers/nlp/nlopt_solver.h"
#include "rcmik/solvers/nlp/point_nlp.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/restoration.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/data_files.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

std::unique_ptr<IkSolver> MakeBackend(const std::string& name) {
  if (name == "nlopt") return std::make_unique<NloptSolver>();
  if (name == "ceres") return std::make_unique<CeresSolver>();
  if (name == "ipopt") return std::make_unique<IpoptSolver>();
  return nullptr;
}

using testing::ScenarioFile;

// Budgets of every test here: an iteration budget and a time budget so large
// that it is never reached, so that the outcome does not depend on the speed
// of the machine (sanitizers, load); the scenarios' own 10 ms wall-clock
// budget is measured by bench/nlp_benchmark.cc, and the time budget's
// mapping onto kTimeBudget by NlpTimeBudgetTest below.
constexpr int kTestIterations = 1000;
constexpr double kTestTimeMs = 1e4;

void UseTestBudgets(Scenario& scenario) {
  scenario.solver.max_iterations = kTestIterations;
  scenario.solver.max_time_ms = kTestTimeMs;
}

struct TrackCase {
  std::string backend, scenario;
  bool manipulability;
};

std::string CaseName(const ::testing::TestParamInfo<TrackCase>& info) {
  return info.param.backend + "_" + info.param.scenario + (info.param.manipulability ? "_m" : "");
}

class NlpTrackTest : public ::testing::TestWithParam<TrackCase> {};

TEST_P(NlpTrackTest, EveryPointConvergesWithinLimits) {
  const TrackCase& c = GetParam();
  Scenario scenario = LoadScenario(ScenarioFile(c.scenario));
  scenario.solver.manipulability = c.manipulability;
  UseTestBudgets(scenario);
  const ScenarioInstance instance = InstantiateScenario(scenario);  // all 100 points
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

INSTANTIATE_TEST_SUITE_P(PaperScenarios, NlpTrackTest, ::testing::ValuesIn(TrackCases()), CaseName);

// Unreachable targets end in a non-converged status (by the iteration
// budget or a stall, not the clock), with a finite q inside the limits and
// no exception.
class NlpUnreachableTest : public ::testing::TestWithParam<std::string> {};

void ExpectCleanFailure(IkSolver& solver, const ScenarioInstance& instance, const Pose& target) {
  SolveResult result;
  ASSERT_NO_THROW(solver.Solve(target, instance.scenario.q0, result));
  EXPECT_NE(result.status, SolveStatus::kConverged);
  EXPECT_NE(result.status, SolveStatus::kTimeBudget) << "the test's time budget is never reached";
  EXPECT_TRUE(result.q.allFinite());
  EXPECT_TRUE(std::isfinite(result.pose_error));
  EXPECT_TRUE(std::isfinite(result.rcm_error));
  EXPECT_TRUE(((result.q - instance.model.lower_limits()).array() >= 0.0).all());
  EXPECT_TRUE(((instance.model.upper_limits() - result.q).array() >= 0.0).all());
}

ScenarioInstance TestInstance(const std::string& name, int points = 2) {
  Scenario scenario = LoadScenario(ScenarioFile(name));
  UseTestBudgets(scenario);
  return InstantiateScenario(scenario, points);
}

TEST_P(NlpUnreachableTest, TargetThreeMetresAway) {
  const ScenarioInstance instance = TestInstance("kc1_helix_rcm");
  auto solver = MakeBackend(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  Pose target = instance.path[0];
  target.translation() += Vector3(3.0, 0.0, 0.0);
  ExpectCleanFailure(*solver, instance, target);

  const ScenarioInstance free_instance = TestInstance("kc2_lissajous");
  auto free_solver = MakeBackend(GetParam());
  free_solver->Setup(free_instance.model, free_instance.rcm, free_instance.scenario.solver);
  Pose free_target = free_instance.path[0];
  free_target.translation() += Vector3(0.0, 0.0, 3.0);
  ExpectCleanFailure(*free_solver, free_instance, free_target);
}

TEST_P(NlpUnreachableTest, TrocarOneMetreFromTheShaft) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  scenario.rcm->trocar += Vector3(0.0, 0.0, -1.0);
  UseTestBudgets(scenario);
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  auto solver = MakeBackend(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  ExpectCleanFailure(*solver, instance, instance.path[0]);
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpUnreachableTest,
                         ::testing::Values("nlopt", "ceres", "ipopt"));

// A point a backend does not converge returns nothing farther from the
// tolerances (IkEvaluation::shortfall) than its seed, the point before it
// (NlpSolverBase, step 5): on the oblique arm's path, points where the pose
// and the RCM cannot both be met, ipopt had ended at the pose with the shaft
// 4-15 cm off the trocar its seed had kept.
class NlpSeedTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpSeedTest, AnUnconvergedPointIsNoFartherFromTheTolerancesThanItsSeed) {
  Scenario scenario =
      LoadScenario(std::string(RCMIK_TEST_DATA_DIR) + "/oblique_lissajous_rcm.yaml");
  UseTestBudgets(scenario);
  const ScenarioInstance instance = InstantiateScenario(scenario, 30);
  auto solver = MakeBackend(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  IkEvaluation at_seed(solver->problem());
  VectorX seed = instance.scenario.q0;
  SolveResult result;
  int unconverged = 0;
  for (std::size_t i = 0; i < instance.path.size(); ++i) {
    solver->Solve(instance.path[i], seed, result);
    if (result.status != SolveStatus::kConverged && result.status != SolveStatus::kFallback) {
      ++unconverged;
      at_seed.Evaluate(seed, instance.path[i], /*with_tasks=*/false);
      const Shortfall reached = solver->evaluation().shortfall();
      EXPECT_FALSE(at_seed.shortfall() < reached)
          << "point " << i << " (" << ToString(result.status) << "): top level's error ratio "
          << reached.top << ", largest " << reached.largest << " against the seed's "
          << at_seed.shortfall().top << ", " << at_seed.shortfall().largest << "; RCM error "
          << result.rcm_error << " m";
    }
    seed = result.q;
  }
  EXPECT_GT(unconverged, 0) << "the path no longer has the points it tests";
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpSeedTest, ::testing::Values("nlopt", "ceres", "ipopt"));

// A tiny time budget ends in kTimeBudget (or converged / fallback, on a fast machine)
// within a bounded wall time: each backend checks the clock at least once per
// iteration (Ipopt's intermediate_callback, NLopt's maxtime and objective,
// Ceres' max_solver_time_in_seconds, the restoration's out_of_time). The
// bound is generous (50x the budget + 100 ms): this is not a speed test.
class NlpTimeBudgetTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpTimeBudgetTest, TinyBudgetEndsInTimeBudget) {
  // The first helix point is far from q0 (2.8 rad of reorientation on
  // KC-2): a solve takes milliseconds, far over the 0.05 ms budget.
  for (const char* name : {"kc1_helix_rcm", "kc2_helix_rcm"}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    scenario.solver.max_time_ms = 0.05;
    const ScenarioInstance instance = InstantiateScenario(scenario, 2);
    auto solver = MakeBackend(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    SolveResult result;
    solver->Solve(instance.path[0], instance.scenario.q0, result);
    // kFallback: the restoration reached the tolerances within the budget,
    // the backend's solve from there did not.
    EXPECT_TRUE(result.status == SolveStatus::kTimeBudget ||
                result.status == SolveStatus::kConverged || result.status == SolveStatus::kFallback)
        << name << ": " << ToString(result.status) << " " << result.message;
    EXPECT_LT(result.solve_time_us, 1e3 * (50.0 * scenario.solver.max_time_ms + 100.0)) << name;
    EXPECT_TRUE(result.q.allFinite());
  }
}

// A point the clock decided says so, whatever its status: a fallback after
// the backend's solve from the restored point ran out of time is one (at
// 0.3 ms ipopt had ended 20 of 20 points so with clock_cut false; a
// helper's sweep).
TEST_P(NlpTimeBudgetTest, AFallbackTheClockDecidedIsMarked) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  scenario.solver.max_time_ms = 0.3;
  scenario.solver.manipulability = false;
  const ScenarioInstance instance = InstantiateScenario(scenario, 20);
  auto solver = MakeBackend(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  SolveResult result;
  VectorX seed = instance.scenario.q0;
  for (std::size_t i = 0; i < instance.path.size(); ++i) {
    solver->Solve(instance.path[i], seed, result);
    const bool out_of_time =
        std::string_view(result.message) == Restoration::FallbackMessage(SolveStatus::kTimeBudget);
    if (out_of_time || result.status == SolveStatus::kTimeBudget) {
      EXPECT_TRUE(result.clock_cut)
          << "point " << i << ": " << ToString(result.status) << ", " << result.message;
    }
    seed = result.q;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpTimeBudgetTest, ::testing::Values("nlopt", "ceres", "ipopt"));

// The same with a distance constraint (nlopt, ipopt): the restoration from
// the far seed is cut by the clock, which is a time budget, not an
// infeasibility (before, such points ended `infeasible`, the restoration's
// failure read as a pose the constraints do not allow; found by a sweep).
class NlpConstrainedTimeBudgetTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpConstrainedTimeBudgetTest, TinyBudgetIsATimeBudgetNotAnInfeasibility) {
  Scenario scenario = LoadScenario(ScenarioFile("kc2_helix_rcm"));
  scenario.solver.max_time_ms = 0.05;
  TaskSpec plane;
  plane.type = "distance";
  plane.frame = "link_ee";
  plane.plane = HalfSpace{Vector3(0.0, 0.0, 0.0), Vector3::UnitZ()};  // far below the path
  scenario.constraints = {plane};
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  auto solver = MakeBackend(GetParam());
  SetupForScenario(*solver, instance, instance.scenario.solver);
  SolveResult result;
  solver->Solve(instance.path[0], instance.scenario.q0, result);
  EXPECT_TRUE(result.status == SolveStatus::kTimeBudget ||
              result.status == SolveStatus::kConverged || result.status == SolveStatus::kFallback)
      << ToString(result.status) << " " << result.message;
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpConstrainedTimeBudgetTest,
                         ::testing::Values("nlopt", "ipopt"));

// The restoration fallback (rcmik/solvers/restoration.h) is kFallback, never
// kConverged. q0 is far from the first Lissajous point, so ceres and ipopt
// restore it first (FarFromFeasible); the restoration takes r iterations
// (measured below), and with max_iterations = r + 1 the point's budget
// leaves the backend one iteration, which does not finish its own solve
// (manipulability on). The returned q is exactly the restoration's point
// from the seed, it meets the tolerances, `message` says how the backend's
// own solve ended, and tracking counts such points as `fallback` and seeds
// the next point with them. Deterministic: iteration budgets only, no
// clock. (nlopt solves from the seed first, and its retry from a restored
// seed gets what that solve leaves of the budget: none here.)
class NlpFallbackTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpFallbackTest, RestoredPointIsAFallbackNotAConvergence) {
  for (const char* name : {"kc1_lissajous", "kc2_lissajous"}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    UseTestBudgets(scenario);
    scenario.solver.manipulability = true;
    const ScenarioInstance restoration_instance = InstantiateScenario(scenario, 4);
    int restoration_iterations = 0;
    {
      const IkProblem definition(restoration_instance.model, restoration_instance.rcm,
                                 restoration_instance.scenario.solver);
      IkEvaluation problem(definition);
      Restoration restoration;
      restoration.Setup(problem);
      VectorX q = scenario.q0;
      ASSERT_TRUE(restoration.Run(restoration_instance.path[0], q, restoration_iterations,
                                  [] { return false; }));
    }
    scenario.solver.max_iterations = restoration_iterations + 1;
    const ScenarioInstance instance = InstantiateScenario(scenario, 4);
    auto solver = MakeBackend(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    SolveResult result;
    solver->Solve(instance.path[0], scenario.q0, result);
    ASSERT_EQ(result.status, SolveStatus::kFallback)
        << name << ": " << ToString(result.status) << " " << result.message;
    EXPECT_LE(result.iterations, scenario.solver.max_iterations) << name;
    EXPECT_NE(std::string(result.message).find("iteration budget"), std::string::npos)
        << result.message;
    EXPECT_LT(result.pose_error, scenario.solver.max_error) << name;
    EXPECT_LT(result.rcm_error, scenario.solver.rcm_error_max) << name;
    EXPECT_FALSE(result.limit_violation);

    // The same restoration from the same seed gives the same q.
    const IkProblem definition(instance.model, instance.rcm, instance.scenario.solver);
    IkEvaluation problem(definition);
    Restoration restoration;
    restoration.Setup(problem);
    VectorX restored = scenario.q0;
    int iterations = 0;
    ASSERT_TRUE(restoration.Run(instance.path[0], restored, iterations, [] { return false; }));
    EXPECT_LT((result.q - restored).lpNorm<Eigen::Infinity>(), 1e-12) << name;

    // Tracking: fallback points are counted apart from converged ones and
    // seed the next point.
    auto tracker = MakeBackend(GetParam());
    tracker->Setup(instance.model, instance.rcm, instance.scenario.solver);
    const TrackResult track = TrackPath(*tracker, instance);
    const TrackSummary& s = track.summary;
    EXPECT_GT(s.fallback, 0) << name;
    for (const PointRecord& p : track.points) {
      EXPECT_LE(p.iterations, scenario.solver.max_iterations) << name << " point " << p.index;
    }
    int fallback = 0;
    for (const PointRecord& p : track.points) fallback += p.status == SolveStatus::kFallback;
    EXPECT_EQ(fallback, s.fallback);
    ASSERT_EQ(track.points[0].status, SolveStatus::kFallback) << name;
    auto check = MakeBackend(GetParam());
    check->Setup(instance.model, instance.rcm, instance.scenario.solver);
    SolveResult second;
    check->Solve(instance.path[1], track.points[0].q, second);
    EXPECT_EQ(second.status, track.points[1].status) << name;
    EXPECT_LT((second.q - track.points[1].q).lpNorm<Eigen::Infinity>(), 1e-12) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpFallbackTest, ::testing::Values("ceres", "ipopt"));

// max_iterations caps every NLP backend's whole solve of a point: the
// backend's solves, its retries and the restorations before them take what
// the budget has left (from a helper's sweep: with a budget of 1, nlopt,
// ceres and ipopt ended fallback after 6-13 iterations, and ipopt converged
// after 10 with a budget of 5). The first point of kc1_helix_rcm from q0.
class NlpIterationBudgetTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpIterationBudgetTest, NoSolveTakesMoreIterationsThanTheBudget) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  UseTestBudgets(scenario);
  for (const int budget : {1, 2, 5, 20}) {
    for (const bool manipulability : {false, true}) {
      scenario.solver.max_iterations = budget;
      scenario.solver.manipulability = manipulability;
      const ScenarioInstance instance = InstantiateScenario(scenario, 4);
      auto solver = MakeBackend(GetParam());
      solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
      SolveResult result;
      solver->Solve(instance.path[0], scenario.q0, result);
      const std::string where = "budget " + std::to_string(budget) +
                                (manipulability ? ", m on: " : ", m off: ") +
                                std::string(ToString(result.status));
      EXPECT_LE(result.iterations, budget) << where;
      EXPECT_GE(result.iterations, 0) << where;
      if (budget == 1) {
        EXPECT_NE(result.status, SolveStatus::kConverged) << where;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpIterationBudgetTest,
                         ::testing::Values("nlopt", "ceres", "ipopt"));

// A tolerance tighter than the damping's compromise: ceres' least squares
// damp toward the seed (sqrt(K_d2) (q - seed)), so their minimum misses the
// pose by ~ K_d2 |q - seed| / sigma^2, above 1e-10 from seeds 0.3 rad off:
// before the correction from the minimum, damped toward it, also ran
// without an objective, each of these solves ended `fallback` (the
// restored point; 0 of 6 converged at 761d51c). Targets by forward
// kinematics of configurations inside the limits, so reachable.
TEST(CeresToleranceTest, ATightToleranceIsReachedNotLeftToTheFallback) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_lissajous"));
  UseTestBudgets(scenario);
  scenario.solver.manipulability = false;
  scenario.solver.max_error = 1e-10;
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  const Model& model = instance.model;
  CeresSolver solver;
  solver.Setup(model, instance.rcm, instance.scenario.solver);
  Data data(model);
  const int n = model.num_joints();
  const VectorX lo = model.lower_limits(), hi = model.upper_limits();
  int converged = 0;
  constexpr int kTargets = 6;
  for (int k = 0; k < kTargets; ++k) {
    // Deterministic configurations in the middle of the ranges, seeds 0.3 rad off.
    VectorX q(n), seed(n);
    for (int j = 0; j < n; ++j) {
      const double t = 0.5 + 0.3 * std::sin(1.7 * (j + 1) + 2.3 * k);
      q[j] = lo[j] + t * (hi[j] - lo[j]);
      seed[j] = std::clamp(q[j] + 0.3 * std::cos(0.9 * (j + 1) + 1.1 * k), lo[j], hi[j]);
    }
    ForwardKinematics(model, data, q);
    const Pose target = data.X_BF[static_cast<std::size_t>(model.tip_frame())];
    SolveResult result;
    solver.Solve(target, seed, result);
    converged += result.status == SolveStatus::kConverged;
    EXPECT_TRUE(result.status == SolveStatus::kConverged || result.status == SolveStatus::kFallback)
        << k << ": " << ToString(result.status) << " " << result.message;
    EXPECT_LT(result.pose_error, 1e-10) << k;
  }
  EXPECT_EQ(converged, kTargets);
}

// A chain whose manipulability optimum sits on a prismatic joint's bound:
// on the 12-joint iiwa with its insertion stage (0 .. 0.15 m, docs/chains.md)
// m grows with the insertion, so with manipulability on every backend drives
// joint_insertion to its upper limit. Before, `ceres` ended every point
// `fallback` there (its steps clamped at the bound, LM stalled with the pose
// and RCM errors at 1e-4-1e-2; and the m_ref residual's pull, which grows
// with m^2, kept them above the tolerances) and `ipopt` spent 25 iterations
// on the first Lissajous point. Every point must converge, with the
// insertion at its bound on at least half of them (measured: nlopt and
// ipopt all 20, ceres 14 and 13: its soft pull settles up to ~0.1 mm short).
class NlpPrismaticBoundTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpPrismaticBoundTest, OptimumOnTheInsertionLimitConverges) {
  for (const char* name : {"iiwa_insertion_helix_rcm", "iiwa_insertion_lissajous"}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    UseTestBudgets(scenario);
    scenario.solver.manipulability = true;
    const ScenarioInstance instance = InstantiateScenario(scenario, 20);
    int insertion = -1;
    for (int i = 0; i < instance.model.num_joints(); ++i) {
      if (instance.model.joints()[i].name == "joint_insertion") insertion = i;
    }
    ASSERT_GE(insertion, 0) << name;
    const Joint& joint = instance.model.joints()[insertion];
    ASSERT_EQ(joint.type, JointType::kPrismatic) << name;
    auto solver = MakeBackend(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    const TrackResult result = TrackPath(*solver, instance);
    int at_bound = 0;
    for (const PointRecord& p : result.points) {
      EXPECT_EQ(p.status, SolveStatus::kConverged)
          << name << ", point " << p.index << ": " << ToString(p.status) << ", pose error "
          << p.pose_error << ", RCM error " << p.rcm_error_m << ", insertion " << p.q[insertion];
      at_bound += joint.upper - p.q[insertion] < 1e-6 ? 1 : 0;
    }
    EXPECT_EQ(result.summary.joint_limit_violations, 0) << name;
    EXPECT_GE(at_bound, 10) << name << ": points with the insertion at its upper limit";
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpPrismaticBoundTest,
                         ::testing::Values("nlopt", "ceres", "ipopt"));

// An NLopt stop by its evaluation budget is never `converged`, even at a
// point within the tolerances: with max_iterations = 1 SLSQP evaluates only
// its start, here a feasible one (the restored first point; manipulability on,
// so it is not the optimum), and returns it. Before, MAXEVAL_REACHED at a
// feasible point was reported as converged; now the backend's status is
// kMaxIterations and the point comes back as kFallback (the restoration from
// the seed converges at once, the solve from it stops by its budget again).
TEST(NloptBudgetTest, EvaluationBudgetStopIsNotConverged) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  UseTestBudgets(scenario);
  scenario.solver.manipulability = true;
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  const IkProblem definition(instance.model, instance.rcm, instance.scenario.solver);
  IkEvaluation problem(definition);
  Restoration restoration;
  restoration.Setup(problem);
  VectorX seed = scenario.q0;
  int iterations = 0;
  ASSERT_TRUE(restoration.Run(instance.path[0], seed, iterations, [] { return false; }));

  scenario.solver.max_iterations = 1;
  NloptSolver solver;
  solver.Setup(instance.model, instance.rcm, scenario.solver);
  SolveResult result;
  solver.Solve(instance.path[0], seed, result);
  EXPECT_NE(result.status, SolveStatus::kConverged);
  EXPECT_EQ(result.status, SolveStatus::kFallback) << result.message;
  EXPECT_NE(std::string(result.message).find("iteration budget"), std::string::npos)
      << result.message;
  EXPECT_EQ(result.q, seed);
  EXPECT_LT(result.pose_error, scenario.solver.max_error);

  // With a budget it does not reach, the same solve converges (the optimum).
  scenario.solver.max_iterations = kTestIterations;
  NloptSolver full;
  full.Setup(instance.model, instance.rcm, scenario.solver);
  full.Solve(instance.path[0], seed, result);
  EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
  problem.Evaluate(seed, instance.path[0], /*with_tasks=*/false);
  EXPECT_GT(result.manipulability, problem.manipulability());
}

// `ipopt` and `nlopt` solve the same NLP: from the same seed (the converged
// previous point) they reach the same local optimum on a fixed set of points.
// The objective is flat along the self-motion (w_reg = 0.01, m near its
// maximum), so the backends' stopping rules leave q and m slightly apart
// (docs/nlp_solvers.md): the tolerances are 1e-3 rad and 1e-5.
TEST(NlpAgreementTest, IpoptAndNloptReachTheSameOptimum) {
  for (const char* name : {"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous", "kc2_lissajous"}) {
    for (bool m : {true, false}) {
      Scenario scenario = LoadScenario(ScenarioFile(name));
      scenario.solver.manipulability = m;
      UseTestBudgets(scenario);
      const ScenarioInstance instance = InstantiateScenario(scenario);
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

// With manipulability on, `ipopt` maximises the exact m(q) at every point,
// while `hqp` follows its linearisation (eq. 13): along the same path its
// average m is at least hqp's (docs/nlp_solvers.md lists the values).
TEST(NlpManipulabilityTest, IpoptAverageAtLeastHqp) {
  for (const char* name : {"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous", "kc2_lissajous"}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    scenario.solver.manipulability = true;
    UseTestBudgets(scenario);
    const ScenarioInstance instance = InstantiateScenario(scenario);
    IpoptSolver ipopt_solver;
    std::unique_ptr<IkSolver> hqp = CreateSolver("hqp");
    ipopt_solver.Setup(instance.model, instance.rcm, instance.scenario.solver);
    hqp->Setup(instance.model, instance.rcm, instance.scenario.solver);
    const TrackSummary ipopt_summary = TrackPath(ipopt_solver, instance).summary;
    const TrackSummary hqp_summary = TrackPath(*hqp, instance).summary;
    ASSERT_EQ(ipopt_summary.converged, ipopt_summary.points) << name;
    ASSERT_EQ(hqp_summary.converged, hqp_summary.points) << name;
    EXPECT_GE(ipopt_summary.avg_manipulability, hqp_summary.avg_manipulability) << name;
  }
}

// PointNlp's Lagrangian Hessian (forward differences, step 1e-7, what
// `ipopt` uses) against the central-difference Jacobian of the analytic
// Lagrangian gradient (tests/support), at random configurations with random
// multipliers, on both chains with manipulability on (where the Hessian of -m
// enters) and off.
TEST(PointNlpTest, LagrangianHessianMatchesCentralDifferences) {
  for (const char* name : {"kc1_helix_rcm", "kc2_helix_rcm"}) {
    for (bool m : {true, false}) {
      Scenario scenario = LoadScenario(ScenarioFile(name));
      scenario.solver.manipulability = m;
      const ScenarioInstance instance = InstantiateScenario(scenario, 2);
      const IkProblem definition(instance.model, instance.rcm, instance.scenario.solver);
      IkEvaluation problem(definition);
      PointNlp nlp;
      nlp.Setup(problem);
      const int n = nlp.num_variables();
      for (unsigned seed = 1; seed <= 3; ++seed) {
        const VectorX q = rcmik::testing::RandomConfiguration(instance.model.lower_limits(),
                                                              instance.model.upper_limits(), seed);
        ASSERT_TRUE(nlp.Reset(instance.path[0], instance.scenario.q0, q));
        const VectorX lambda = VectorX::Random(nlp.num_constraints());
        const double sigma = 0.7;
        MatrixX H(n, n);
        ASSERT_TRUE(nlp.LagrangianHessian(q.data(), sigma, lambda.data(), H));
        EXPECT_TRUE(H.isApprox(H.transpose()));
        const auto gradient = [&](const VectorX& x) {
          VectorX g(n);
          EXPECT_TRUE(nlp.LagrangianGradient(x.data(), sigma, lambda.data(), g));
          return g;
        };
        // Forward differences: error O(h |d3 L|) + O(eps / h), about 1e-6 here.
        EXPECT_TRUE(rcmik::testing::MatchesCentralDifference(gradient, q, H, 1e-5))
            << name << " m " << m << " seed " << seed;
      }
    }
  }
}

// ---- The stack (issue 12): constraints and custom levels ----

constexpr double kPlaneZ = 0.279;

// KC-2's RCM helix with a plane the tip may not cross (z = 0.279 m; the
// helix runs z = 0.264..0.304 m, so its lower turns lie below it), built
// here rather than read from a scenario file.
ScenarioInstance TissuePlaneHelix() {
  Scenario scenario = LoadScenario(ScenarioFile("kc2_helix_rcm"));
  UseTestBudgets(scenario);
  TaskSpec plane;
  plane.type = "distance";
  plane.frame = "link_ee";
  plane.plane = HalfSpace{Vector3(0.0, 0.0, kPlaneZ), Vector3::UnitZ()};
  plane.min = 0.0;
  scenario.constraints = {plane};
  return InstantiateScenario(scenario);
}

class NlpDistanceConstraintTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpDistanceConstraintTest, EveryPointKeepsThePlaneAndPointsAboveItConverge) {
  const ScenarioInstance instance = TissuePlaneHelix();
  std::unique_ptr<IkSolver> solver = MakeBackend(GetParam());
  SetupForScenario(*solver, instance, instance.scenario.solver);
  ASSERT_EQ(solver->problem().stack().constraints.size(), 1u);
  const TrackResult result = TrackPath(*solver, instance);
  ASSERT_EQ(result.points.size(), instance.path.size());
  const Model& model = instance.model;
  Data data(model);
  int above = 0, below = 0;
  for (const PointRecord& p : result.points) {
    // The clearance by forward kinematics: every point keeps it.
    ForwardKinematics(model, data, p.q);
    const double clearance = data.X_BF[model.tip_frame()].translation().z() - kPlaneZ;
    EXPECT_GE(clearance, -1e-6) << GetParam() << " point " << p.index;
    const double target_z = instance.path[p.index].translation().z();
    if (target_z > kPlaneZ + 1e-3) {
      ++above;
      EXPECT_EQ(p.status, SolveStatus::kConverged) << GetParam() << " point " << p.index;
    } else if (target_z < kPlaneZ - 1e-3) {
      // The plane keeps the pose from being reached: the relaxed NLP's point
      // (nlp_solver_base.h step 4), with the RCM held and the tip on the
      // plane (the nearest pose in least squares presses it there).
      ++below;
      EXPECT_EQ(p.status, SolveStatus::kInfeasible) << GetParam() << " point " << p.index;
      EXPECT_LT(p.rcm_error_m, instance.scenario.solver.rcm_error_max) << "point " << p.index;
      EXPECT_LT(clearance, 1e-4) << GetParam() << " point " << p.index;
      EXPECT_GT(p.pose_error, 0.5 * (kPlaneZ - target_z)) << "point " << p.index;
    }
  }
  EXPECT_GT(above, 20);
  EXPECT_GT(below, 20);
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpDistanceConstraintTest, ::testing::Values("nlopt", "ipopt"));

// The relaxed form of the point NLP (NlpForm::kRelaxed) on the paper's
// stack with the plane: the RCM's 2 rows stay equalities and the plane an
// inequality, the pose becomes (1/2)|e|^2 (e = Log6, |e| the pose error),
// no -log m; its analytic gradient against central differences.
TEST(PointNlpTest, RelaxedFormIsThePoseInLeastSquaresWithItsGradient) {
  const ScenarioInstance instance = TissuePlaneHelix();
  const std::optional<Stack> stack = ScenarioStack(instance, StackLayout::kTwoLevel);
  ASSERT_TRUE(stack);
  const IkProblem definition(instance.model, instance.rcm, instance.scenario.solver, *stack);
  IkEvaluation problem(definition);
  PointNlp nlp;
  const NlpWeights weights;
  nlp.Setup(problem, weights, NlpForm::kRelaxed);
  EXPECT_TRUE(nlp.relaxes());
  EXPECT_EQ(nlp.num_equalities(), 2);
  EXPECT_EQ(nlp.num_inequalities(), 1);
  const VectorX& seed = instance.scenario.q0;
  for (unsigned s = 1; s <= 3; ++s) {
    const VectorX q = rcmik::testing::RandomConfiguration(instance.model.lower_limits(),
                                                          instance.model.upper_limits(), s);
    ASSERT_TRUE(nlp.Reset(instance.path[0], seed, q));
    const double pose_error = problem.pose_error();
    EXPECT_NEAR(nlp.objective(),
                0.5 * pose_error * pose_error + 0.5 * weights.w_relaxed * (q - seed).squaredNorm(),
                1e-12 * (1.0 + nlp.objective()));
    EXPECT_NEAR(nlp.constraints()[2], problem.min_clearance(), 1e-15);
    const MatrixX analytic = nlp.gradient().transpose();
    const auto objective = [&](const VectorX& x) {
      EXPECT_TRUE(nlp.Evaluate(x.data()));
      return VectorX::Constant(1, nlp.objective());
    };
    EXPECT_TRUE(rcmik::testing::MatchesCentralDifference(objective, q, analytic)) << "seed " << s;
  }
}

// IkSolver::Step of the NLP backends (LinearisedStep) holds the plane as a
// velocity damper, dc/dq qdot >= -gain c: from a converged point 9 mm above
// the plane toward a target 11 mm below it, the rate of the clearance along
// qdot (central differences by forward kinematics) is at least -gain c,
// where the same step without the constraint drives the tip through it.
TEST(NlpStepTest, LinearisedStepHoldsTheDistanceDamper) {
  const ScenarioInstance instance = TissuePlaneHelix();
  const Model& model = instance.model;
  Data data(model);
  const auto clearance = [&](const VectorX& q) {
    ForwardKinematics(model, data, q);
    return data.X_BF[model.tip_frame()].translation().z() - kPlaneZ;
  };
  for (const std::string name : {"nlopt", "ipopt"}) {
    std::unique_ptr<IkSolver> solver = MakeBackend(name);
    SetupForScenario(*solver, instance, instance.scenario.solver);
    std::unique_ptr<IkSolver> unconstrained = MakeBackend(name);
    unconstrained->Setup(model, instance.rcm, instance.scenario.solver);
    SolveResult solved;
    solver->Solve(instance.path[60], StartConfiguration(instance), solved);
    ASSERT_TRUE(solved.status == SolveStatus::kConverged || solved.status == SolveStatus::kFallback)
        << name << " " << ToString(solved.status);
    const VectorX& q = solved.q;
    const double c = clearance(q);
    ASSERT_GT(c, 5e-3) << name;
    const Pose& below = instance.path[10];
    ASSERT_LT(below.translation().z(), kPlaneZ - 5e-3);
    VectorX qdot(model.num_joints()), qdot_free(model.num_joints());
    ASSERT_EQ(solver->Step(below, q, qdot), StepStatus::kOk) << name;
    ASSERT_EQ(unconstrained->Step(below, q, qdot_free), StepStatus::kOk) << name;
    const double h = 1e-6;
    const auto rate = [&](const VectorX& v) {
      return (clearance(q + h * v) - clearance(q - h * v)) / (2.0 * h);
    };
    const double gain = solver->problem().stack().constraints[0].gain;
    EXPECT_GE(rate(qdot), -gain * c - 1e-6) << name;
    EXPECT_LT(rate(qdot_free), -gain * c - 1e-3) << name << ": the damper was not active";
  }
}

// ceres (least squares: no inequalities but the joint limits) and nsp refuse
// the stack at Setup with an InputError; ceres names the task (nsp's message
// names the kind: rcmik/solvers/nsp, not this suite's).
TEST(NlpDistanceConstraintRefusalTest, CeresAndNspRefuseNamingTheTask) {
  const ScenarioInstance instance = TissuePlaneHelix();
  for (const std::string name : {"ceres", "nsp"}) {
    std::unique_ptr<IkSolver> solver = CreateSolver(name);
    try {
      SetupForScenario(*solver, instance, instance.scenario.solver);
      ADD_FAILURE() << name << " accepted a distance constraint";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(name + ": ", 0), 0u) << message;
      if (name == "ceres") {
        EXPECT_NE(message.find("constraints[0] 'distance'"), std::string::npos) << message;
      }
    }
  }
}

// An equality-only custom stack, [[rcm], [position]]: every equality of
// every level is a constraint of the NLP, and each point converges on it.
class NlpCustomStackTest : public ::testing::TestWithParam<std::string> {
 protected:
  // Every point converged, the RCM met and, by forward kinematics, the
  // tip's position (and with axis_too its z axis) on the target's.
  static void ExpectEveryPointConverged(const TrackResult& result, const ScenarioInstance& instance,
                                        bool axis_too) {
    const Model& model = instance.model;
    const SolverSettings& s = instance.scenario.solver;
    Data data(model);
    for (const PointRecord& p : result.points) {
      EXPECT_EQ(p.status, SolveStatus::kConverged) << GetParam() << " point " << p.index;
      EXPECT_LT(p.rcm_error_m, s.rcm_error_max) << "point " << p.index;
      ForwardKinematics(model, data, p.q);
      const Pose& X = data.X_BF[model.tip_frame()];
      const Pose& target = instance.path[p.index];
      EXPECT_LT((X.translation() - target.translation()).norm(), s.max_error)
          << GetParam() << " point " << p.index;
      if (!axis_too) continue;
      const double cosine = X.linear().col(2).dot(target.linear().col(2));
      EXPECT_LT(std::acos(std::clamp(cosine, -1.0, 1.0)), s.max_error)
          << GetParam() << " point " << p.index;
    }
  }
};

TEST_P(NlpCustomStackTest, RcmThenPositionConverges) {
  Scenario scenario = LoadScenario(ScenarioFile("kc2_helix_rcm"));
  UseTestBudgets(scenario);
  TaskSpec rcm, position;
  rcm.type = "rcm";
  position.type = "position";
  scenario.tasks = {{rcm}, {position}};
  const ScenarioInstance instance = InstantiateScenario(scenario);
  std::unique_ptr<IkSolver> solver = MakeBackend(GetParam());
  SetupForScenario(*solver, instance, instance.scenario.solver);
  ExpectEveryPointConverged(TrackPath(*solver, instance), instance, /*axis_too=*/false);
}

// [[rcm], [position], [axis]] on KC-1's 9 joints: the axis task's rows hold
// the position's, so the NLP leaves the position's out (2 + 5 equality rows,
// not 10, which both backends refused as more rows than joints).
TEST_P(NlpCustomStackTest, RcmPositionAxisOnNineJoints) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  UseTestBudgets(scenario);
  scenario.solver.manipulability = false;
  TaskSpec rcm, position, axis;
  rcm.type = "rcm";
  position.type = "position";
  axis.type = "axis";
  scenario.tasks = {{rcm}, {position}, {axis}};
  const ScenarioInstance instance = InstantiateScenario(scenario, 10);
  std::unique_ptr<IkSolver> solver = MakeBackend(GetParam());
  SetupForScenario(*solver, instance, instance.scenario.solver);
  ExpectEveryPointConverged(TrackPath(*solver, instance), instance, /*axis_too=*/true);
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpCustomStackTest, ::testing::Values("nlopt", "ipopt"));

// With the optimisation off (solver.manipulability false) a stack's
// objectives are left alone, as the differential solvers do: at a seed that
// already meets [[pose, manipulability]] (KC-1, the tip's pose at q0), every
// backend returns the seed converged. Before, the NLP backends kept the
// objective in the program and moved q by 0.3-0.7 rad toward a higher m
// (found by a sweep).
class NlpObjectiveOffTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpObjectiveOffTest, AStackObjectiveIsLeftAloneWithTheOptimisationOff) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_lissajous"));
  UseTestBudgets(scenario);
  scenario.solver.manipulability = false;
  TaskSpec pose, manipulability;
  pose.type = "pose";
  manipulability.type = "manipulability";
  scenario.tasks = {{pose, manipulability}};
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  std::unique_ptr<IkSolver> solver = MakeBackend(GetParam());
  SetupForScenario(*solver, instance, instance.scenario.solver);
  Data data(instance.model);
  ForwardKinematics(instance.model, data, scenario.q0);
  SolveResult result;
  solver->Solve(data.X_BF[instance.model.tip_frame()], scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kConverged) << GetParam() << ": " << result.message;
  EXPECT_LT((result.q - scenario.q0).lpNorm<Eigen::Infinity>(), 1e-9) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpObjectiveOffTest,
                         ::testing::Values("nlopt", "ceres", "ipopt"));

// An optimum on a prismatic bound after the wrist (tests/data/
// extension_line_rcm.yaml: m rises as the extension goes to 0, its lower
// bound): every point converges. Before, Ipopt's filter (theta_max_fact 1e4)
// took a 2.4 rad Newton step that left the constraints by 1.6 and never came
// back: the first point ended `fallback` after 220 iterations (0 of 30 points
// converged on a helper's 30-point path under the default clock).
class NlpExtensionBoundTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpExtensionBoundTest, OptimumOnTheExtensionsBoundConverges) {
  Scenario scenario = LoadScenario(ScenarioFile("test/extension_line_rcm"));
  UseTestBudgets(scenario);
  const ScenarioInstance instance = InstantiateScenario(scenario);
  std::unique_ptr<IkSolver> solver = MakeBackend(GetParam());
  SetupForScenario(*solver, instance, instance.scenario.solver);
  const TrackResult result = TrackPath(*solver, instance);
  for (const PointRecord& p : result.points) {
    EXPECT_EQ(p.status, SolveStatus::kConverged)
        << GetParam() << ", point " << p.index << ": " << p.iterations << " iterations";
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, NlpExtensionBoundTest,
                         ::testing::Values("nlopt", "ceres", "ipopt"));

// An objective's weight scales f, not its optimum: [[manipulability]] alone
// at weight 1e6 ends at least as high in m as at weight 1 (where the pull
// toward the seed weighs more). Before, nlopt stopped at the seed after one
// evaluation, `converged` with m unchanged (SLSQP's first step is the
// gradient, 1e6 there; a helper's sweep); the objective is now scaled as
// Ipopt scales it (its gradient at the start at most 100).
class NlpObjectiveWeightTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NlpObjectiveWeightTest, AHeavyObjectiveIsStillOptimised) {
  Scenario scenario = LoadScenario(ScenarioFile("kc1_lissajous"));
  UseTestBudgets(scenario);
  scenario.solver.manipulability = true;
  TaskSpec manipulability;
  manipulability.type = "manipulability";
  const ScenarioInstance start = InstantiateScenario(scenario, 2);
  const Model& model = start.model;
  Data data(model);
  ForwardKinematics(model, data, scenario.q0);
  Matrix6X J(6, model.num_joints());
  FrameJacobian(model, data, model.tip_frame(), J);
  const double seed_m = Manipulability(J);
  std::vector<double> m;
  for (const double weight : {1.0, 1e6}) {
    manipulability.weight = weight;
    scenario.tasks = {{manipulability}};
    const ScenarioInstance instance = InstantiateScenario(scenario, 2);
    std::unique_ptr<IkSolver> solver = MakeBackend(GetParam());
    SetupForScenario(*solver, instance, instance.scenario.solver);
    SolveResult result;
    solver->Solve(data.X_BF[model.tip_frame()], scenario.q0, result);
    EXPECT_EQ(result.status, SolveStatus::kConverged) << GetParam() << ", weight " << weight;
    m.push_back(result.manipulability);
  }
  EXPECT_GT(m[0], seed_m + 1e-3) << GetParam();
  EXPECT_GE(m[1], m[0] - 1e-6) << GetParam() << ": weight 1e6 against 1 (seed m " << seed_m << ")";
}

// Not ceres, whose objective is a soft residual beside the tasks' (docs/
// nlp_solvers.md): there the weight trades m against them (measured: m 1.107
// at weight 1, 0.897 at 1e6, both converged; ipopt and nlopt 1.139, 1.141).
INSTANTIATE_TEST_SUITE_P(Backends, NlpObjectiveWeightTest, ::testing::Values("nlopt", "ipopt"));

}  // namespace
}  // namespace rcmik
