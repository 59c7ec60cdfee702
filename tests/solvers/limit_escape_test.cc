// The corner escape (IkSolver, solver.h): a point whose correction stalls
// with joints held at their limits is corrected once more from its seed with
// those joints moved inside. On tests/data/random16_helix_rcm.yaml the
// optimisation of the first points drives j5 and the insertion to their
// upper limits, and the correction of the next point stalls there (hqp and
// wqp had converged 23 of its 40 points with the optimisation on, nsp 34;
// all 40 with it off). And TrackPath's retry from earlier points' q, for a
// dead end that no escape from the point's own seed leaves (DeadEnd, below).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/data_files.h"
#include "tests/support/shaft_distance.h"

namespace rcmik {
namespace {

ScenarioInstance CornerScenario(const std::string& name = "test/random16_helix_rcm") {
  Scenario scenario = LoadScenario(testing::ScenarioFile(name));
  scenario.solver.max_time_ms = 1e4;  // the iterations decide, not the machine's load
  return InstantiateScenario(scenario);
}

class DifferentialSolver : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

// Each point from the last converged q, the optimisation's state carried, as
// TrackPath does; every point converges, checked by forward kinematics, and
// some of them only by the escape, which says so and counts both attempts.
// Also on tests/data/random26_lissajous_rcm.yaml, whose corners a tenth of
// the held joints' ranges did not leave (28 of 40 points had converged).
TEST_P(DifferentialSolver, ConvergesWhereTheOptimisationDroveTheArmIntoACorner) {
  const auto& [solver_name, file] = GetParam();
  const ScenarioInstance instance = CornerScenario(file);
  ASSERT_TRUE(instance.scenario.solver.manipulability);
  auto solver = CreateSolver(solver_name);
  SetupForScenario(*solver, instance, instance.scenario.solver);
  const Model& model = instance.model;
  Data data(model);
  VectorX seed = instance.scenario.q0;
  SolveResult result;
  int escaped = 0;
  for (std::size_t i = 0; i < instance.path.size(); ++i) {
    const std::string where = solver_name + " " + file + " point " + std::to_string(i);
    solver->Solve(instance.path[i], seed, result, i == 0 ? nullptr : &result.optimisation);
    ASSERT_EQ(result.status, SolveStatus::kConverged) << where << ": " << result.message;
    if (std::string(result.message).find("moved off the joint limits") != std::string::npos) {
      ++escaped;
      EXPECT_GT(result.iterations, IkSolver::kStallWindow) << where;
    }
    ForwardKinematics(model, data, result.q);
    const Pose& tip = data.X_BF[static_cast<std::size_t>(model.tip_frame())];
    EXPECT_LT((tip.translation() - instance.path[i].translation()).norm(),
              instance.scenario.solver.max_error)
        << where;
    EXPECT_LT(testing::TrocarToShaftSegment(model, *instance.rcm, result.q),
              instance.scenario.solver.rcm_error_max)
        << where;
    EXPECT_TRUE((result.q.array() >= model.lower_limits().array()).all() &&
                (result.q.array() <= model.upper_limits().array()).all())
        << where;
    seed = result.q;
  }
  EXPECT_GT(escaped, 0) << solver_name << " " << file;
}

INSTANTIATE_TEST_SUITE_P(Corner, DifferentialSolver,
                         ::testing::Combine(::testing::Values("hqp", "hqp3", "wqp", "nsp"),
                                            ::testing::Values("test/random16_helix_rcm",
                                                              "test/random26_lissajous_rcm")));

// A dead end (tests/data/random09_helix_rcm.yaml): the optimisation moves the
// arm along its self-motion onto the limits of j5 and the insertion, from
// where point 7 cannot be reached (no seed near there converges, nor the
// corner escape's). TrackPath solves it again from an earlier point's q, and
// the whole path is followed; without the retry (retry_seeds: 0) hqp, hqp3
// and nsp had converged 13 of the 40 points. Every point is checked by
// forward kinematics: tip position, orientation (Log3), RCM, limits.
class DeadEnd : public ::testing::TestWithParam<std::string> {};

TEST_P(DeadEnd, TrackPathRetriesFromAnEarlierPointsSeed) {
  const std::string& solver_name = GetParam();
  ScenarioInstance instance = CornerScenario("test/random09_helix_rcm");
  ASSERT_TRUE(instance.scenario.solver.manipulability);
  ASSERT_EQ(instance.scenario.retry_seeds, kDefaultRetrySeeds);
  auto solver = CreateSolver(solver_name);
  SetupForScenario(*solver, instance, instance.scenario.solver);
  const TrackResult result = TrackPath(*solver, instance);
  const Model& model = instance.model;
  const SolverSettings& s = instance.scenario.solver;
  Data data(model);
  EXPECT_EQ(result.summary.converged, static_cast<int>(instance.path.size())) << solver_name;
  EXPECT_GT(result.summary.earlier_seed_points, 0) << solver_name;
  int retried = 0;
  for (const PointRecord& p : result.points) {
    const std::string where = solver_name + " point " + std::to_string(p.index);
    retried += p.earlier_seed > 0 ? 1 : 0;
    if (p.earlier_seed > 0) {
      EXPECT_LE(p.earlier_seed, kDefaultRetrySeeds) << where;
      EXPECT_GT(p.iterations, IkSolver::kStallWindow) << where;  // the failed attempt counts
    }
    if (p.status != SolveStatus::kConverged) continue;
    ForwardKinematics(model, data, p.q);
    const Pose& tip = data.X_BF[static_cast<std::size_t>(model.tip_frame())];
    const Pose& target = instance.path[static_cast<std::size_t>(p.index)];
    EXPECT_LT((tip.translation() - target.translation()).norm(), s.max_error) << where;
    EXPECT_LT(Log3(tip.linear().transpose() * target.linear()).norm(), s.max_error) << where;
    EXPECT_LT(testing::TrocarToShaftSegment(model, *instance.rcm, p.q), s.rcm_error_max) << where;
    EXPECT_TRUE((p.q.array() >= model.lower_limits().array()).all() &&
                (p.q.array() <= model.upper_limits().array()).all())
        << where;
  }
  EXPECT_EQ(retried, result.summary.earlier_seed_points);

  instance.scenario.retry_seeds = 0;
  const TrackResult without = TrackPath(*solver, instance);
  EXPECT_EQ(without.summary.earlier_seed_points, 0);
  EXPECT_LT(without.summary.converged, result.summary.converged) << solver_name;
}

INSTANTIATE_TEST_SUITE_P(Retry, DeadEnd, ::testing::Values("hqp", "hqp3", "wqp", "nsp"));

// The retry runs only at a point that fails against the joint limits right
// after a converged one: kc1_conflict_rcm's points, which fail by design
// from the first on, take none, nor do the paper's paths, which converge.
TEST(DeadEnd, NoRetryWhereEveryPointFailsOrConverges) {
  for (const std::string name : {"kc1_conflict_rcm", "kc2_helix_rcm"}) {
    Scenario scenario = LoadScenario(testing::ScenarioFile(name));
    scenario.solver.max_time_ms = 1e4;
    const ScenarioInstance instance = InstantiateScenario(scenario, 20);
    auto solver = CreateSolver("hqp");
    SetupForScenario(*solver, instance, instance.scenario.solver);
    const TrackResult result = TrackPath(*solver, instance);
    EXPECT_EQ(result.summary.earlier_seed_points, 0) << name;
  }
}

// The escape's seed: only the joints held at a limit move, each to a quarter
// of its range inside that limit unless the seed is further inside already;
// a continuous joint never moves; nothing to move, no escape.
TEST(LimitEscapeSeed, MovesOnlyTheJointsHeldAtALimit) {
  const ScenarioInstance instance = CornerScenario();
  const Model& model = instance.model;
  const int n = model.num_joints();
  const VectorX lower = model.lower_limits(), upper = model.upper_limits();
  int continuous = -1, upper_held = -1, lower_held = -1, inside = -1;
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(upper[j] - lower[j])) {
      continuous = j;
    } else if (upper_held < 0) {
      upper_held = j;
    } else if (lower_held < 0) {
      lower_held = j;
    } else if (inside < 0) {
      inside = j;
    }
  }
  ASSERT_GE(continuous, 0);
  ASSERT_GE(inside, 0);
  const VectorX mid = 0.5 * (lower + upper);
  VectorX seed = VectorX::Zero(n);
  VectorX stalled = VectorX::Zero(n);
  for (int j = 0; j < n; ++j) {
    if (j != continuous) seed[j] = stalled[j] = mid[j];
  }
  VectorX escape;
  EXPECT_FALSE(IkSolver::LimitEscapeSeed(model, seed, stalled, escape));
  EXPECT_EQ(escape, seed);

  const double range_up = upper[upper_held] - lower[upper_held];
  const double range_low = upper[lower_held] - lower[lower_held];
  seed[upper_held] = upper[upper_held];  // at the limit in the seed too
  stalled[upper_held] = upper[upper_held] - 0.5 * IkSolver::kHeldLimitFraction * range_up;
  seed[lower_held] = lower[lower_held] + 0.02 * range_low;
  stalled[lower_held] = lower[lower_held];
  stalled[inside] = lower[inside];  // held, but the seed's middle is further inside
  seed[continuous] = stalled[continuous] = 1e3;
  ASSERT_TRUE(IkSolver::LimitEscapeSeed(model, seed, stalled, escape));
  EXPECT_DOUBLE_EQ(escape[upper_held],
                   upper[upper_held] - IkSolver::kLimitEscapeFraction * range_up);
  EXPECT_DOUBLE_EQ(escape[lower_held],
                   lower[lower_held] + IkSolver::kLimitEscapeFraction * range_low);
  for (int j = 0; j < n; ++j) {
    if (j != upper_held && j != lower_held) {
      EXPECT_EQ(escape[j], seed[j]) << "joint " << j;
    }
  }
}

}  // namespace
}  // namespace rcmik
