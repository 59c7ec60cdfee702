// `start: auto` (rcmik/solvers/tracking.h StartConfiguration, rcmik/solvers/start_search.h
// SearchStart): a scenario without q0 starts on its first path point with the
// shaft through the trocar, checked by forward kinematics; the midpoints
// alone can fail where a restart succeeds; the choice among converged
// attempts; the error when nothing converges; q0 and `start` must agree.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/joint_sampler.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/restoration.h"
#include "rcmik/solvers/start_search.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/input_error_message.h"

namespace rcmik {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// KC-1 RCM helix (data/scenarios/kc1_helix_rcm.yaml) without q0.
std::string AutoFile() { return std::string(RCMIK_TEST_DATA_DIR) + "/kc1_helix_rcm_auto.yaml"; }

bool WithinLimits(const Model& model, const VectorX& q) {
  return q.allFinite() && (q.array() >= model.lower_limits().array()).all() &&
         (q.array() <= model.upper_limits().array()).all();
}

// The options StartConfiguration searches with: the path after its first point.
StartSearchOptions PathOptions(const ScenarioInstance& instance) {
  StartSearchOptions options;
  options.path.assign(instance.path.begin() + 1, instance.path.end());
  return options;
}

// Pose and RCM errors of q for the first path point, by forward kinematics.
struct Errors {
  double pose, rcm;
};
Errors FirstPointErrors(const ScenarioInstance& instance, const VectorX& q) {
  Data data(instance.model);
  ForwardKinematics(instance.model, data, q);
  const Pose& X_BE = data.X_BF[static_cast<std::size_t>(instance.model.tip_frame())];
  const double pose = Log6(X_BE.inverse() * instance.path.front()).norm();
  RcmState state(instance.model);
  EXPECT_TRUE(ComputeRcm(instance.model, data, *instance.rcm, state));
  return {pose, state.error};
}

// kc2_helix_tissue_plane: the first helix point lies below the tissue plane
// z = 0.279 m that link_ee may not cross. The restoration alone (the
// equalities) reaches that point, below the plane; StartConfiguration moves it
// back above with the RCM held, checked here by forward kinematics.
TEST(FirstPointStart, HoldsTheScenarioConstraints) {
  const ScenarioInstance instance = InstantiateScenario(
      LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/kc2_helix_tissue_plane.yaml"), 10);
  ASSERT_EQ(instance.scenario.start, StartMode::kFirstPoint);
  constexpr double kPlaneZ = 0.279;  // m, the scenario's constraint
  const int tip = instance.model.tip_frame();
  Data data(instance.model);

  // The negative control: the first point from q0 by the restoration alone.
  const IkProblem definition(instance.model, instance.rcm, instance.scenario.solver);
  IkEvaluation evaluation(definition);
  Restoration restoration;
  restoration.Setup(evaluation);
  VectorX q = instance.scenario.q0;
  int iterations = 0;
  ASSERT_TRUE(restoration.Run(instance.path.front(), q, iterations, [] { return false; }));
  ForwardKinematics(instance.model, data, q);
  EXPECT_LT(data.X_BF[tip].translation().z(), kPlaneZ - 1e-3);  // below the plane

  const VectorX start = StartConfiguration(instance);
  EXPECT_TRUE(WithinLimits(instance.model, start));
  ForwardKinematics(instance.model, data, start);
  EXPECT_GE(data.X_BF[tip].translation().z(), kPlaneZ - instance.scenario.solver.max_error);
  const Errors errors = FirstPointErrors(instance, start);
  EXPECT_LE(errors.rcm, instance.scenario.solver.rcm_error_max);
  EXPECT_LT(errors.pose, 0.05);  // as close as the plane allows (measured 0.015)
}

// A first point the restoration cannot meet (tolerances below rounding):
// the message gives the errors beside the tolerances they missed (it gave
// "pose error 1e-16, RCM error 0 m" alone, which reads as converged).
TEST(FirstPointStart, AFailureNamesTheTolerances) {
  Scenario scenario = LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/kc2_helix_rcm.yaml");
  ASSERT_EQ(scenario.start, StartMode::kFirstPoint);
  scenario.solver.max_error = 1e-300;
  const ScenarioInstance instance = InstantiateScenario(scenario, 3);
  const std::string message = InputErrorMessage([&] { StartConfiguration(instance); });
  EXPECT_THAT(message, HasSubstr("start: first_point: the solve of the first path point"));
  EXPECT_THAT(message, HasSubstr("max_error 1e-300"));
  EXPECT_THAT(message, HasSubstr("rcm_error_max 1e-05 m"));
}

TEST(AutoStart, AScenarioWithoutQ0StartsOnTheFirstPointThroughTheTrocar) {
  const Scenario scenario = LoadScenario(AutoFile());
  EXPECT_EQ(scenario.start, StartMode::kAuto);  // the default without q0
  EXPECT_EQ(scenario.q0.size(), 0);
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  ASSERT_TRUE(instance.rcm.has_value());
  const VectorX q = StartConfiguration(instance);
  ASSERT_EQ(q.size(), instance.model.num_joints());
  EXPECT_TRUE(WithinLimits(instance.model, q)) << q.transpose();
  const Errors e = FirstPointErrors(instance, q);
  EXPECT_LT(e.pose, scenario.solver.max_error);
  EXPECT_LT(e.rcm, scenario.solver.rcm_error_max);
  // Deterministic: the same configuration from a fresh instance.
  EXPECT_EQ(StartConfiguration(InstantiateScenario(scenario, 5)), q);
  // It is SearchStart's choice with the default options and the rest of the path.
  const StartSearchResult search = SearchStart(instance.model, instance.rcm, scenario.solver,
                                               instance.path.front(), PathOptions(instance));
  ASSERT_TRUE(search.found());
  EXPECT_EQ(search.attempts[search.chosen].q, q);
}

TEST(AutoStart, TrackingStartsFromIt) {
  Scenario scenario = LoadScenario(AutoFile());
  scenario.solver.manipulability = false;  // nothing to gain by moving away from the start
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  const VectorX start = StartConfiguration(instance);
  auto solver = CreateSolver("wqp");
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  const TrackResult result = TrackPath(*solver, instance);
  ASSERT_EQ(result.points.size(), 5u);
  EXPECT_EQ(result.points.front().status, SolveStatus::kConverged);
  // The first point is met at the start already: the solver barely moves.
  EXPECT_LT((result.points.front().q - start).norm(), 1e-3);
}

// compare and suite find the start once and pass it to every run: the same
// path as TrackPath finding it; a start of the wrong size is an InputError.
TEST(AutoStart, AGivenStartTracksAsTheFoundOne) {
  Scenario scenario = LoadScenario(AutoFile());
  scenario.solver.max_time_ms = 1e5;  // the iterations decide, not the clock
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  auto solver = CreateSolver("hqp");
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  const TrackResult found = TrackPath(*solver, instance);
  const TrackResult given = TrackPath(*solver, instance, StartConfiguration(instance));
  ASSERT_EQ(given.points.size(), found.points.size());
  for (std::size_t i = 0; i < found.points.size(); ++i) {
    EXPECT_EQ(given.points[i].status, found.points[i].status);
    EXPECT_EQ(given.points[i].q, found.points[i].q);
  }
  EXPECT_THROW(TrackPath(*solver, instance, VectorX::Zero(2)), InputError);
}

// Constructed case: on this first point (R_down with the RCM) the LM solve
// from the midpoints (all zero for KC-1: every range is symmetric, the arm
// stretched upright) ends in a local minimum (pose error about 0.49) while
// the seeded restarts converge. Checked with the restarts off and on.
TEST(AutoStart, ARestartSucceedsWhereTheMidpointsFail) {
  const Scenario scenario = LoadScenario(AutoFile());
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  const Pose& target = instance.path.front();

  StartSearchOptions midpoints_only;
  midpoints_only.max_restarts = 0;
  const StartSearchResult alone =
      SearchStart(instance.model, instance.rcm, scenario.solver, target, midpoints_only);
  ASSERT_EQ(alone.attempts.size(), 1u);
  EXPECT_EQ(alone.attempts[0].from, NominalConfiguration(instance.model));
  EXPECT_EQ(alone.attempts[0].from, VectorX::Zero(instance.model.num_joints()));
  EXPECT_FALSE(alone.found());
  EXPECT_EQ(alone.best, 0);
  EXPECT_GT(alone.attempts[0].pose_error, 100 * scenario.solver.max_error);

  const StartSearchResult search =
      SearchStart(instance.model, instance.rcm, scenario.solver, target);
  ASSERT_TRUE(search.found());
  EXPECT_GE(search.chosen, 1);
  EXPECT_FALSE(search.attempts[0].converged);
  const StartAttempt& chosen = search.attempts[static_cast<std::size_t>(search.chosen)];
  EXPECT_TRUE(WithinLimits(instance.model, chosen.q));
  const Errors e = FirstPointErrors(instance, chosen.q);
  EXPECT_LT(e.pose, scenario.solver.max_error);
  EXPECT_LT(e.rcm, scenario.solver.rcm_error_max);
  // The restarts are the sampler's sequence for the default seed.
  JointSampler sampler(instance.model, JointSampler::kDefaultSeed);
  for (std::size_t i = 1; i < search.attempts.size(); ++i) {
    EXPECT_EQ(search.attempts[i].from, sampler.Next()) << "attempt " << i;
  }
}

// Selection rule: the highest m among the first K converged attempts (the
// search stops at the K-th), the earliest on a tie; K = 1: the first converged.
// The rule of SearchStart: among the converged attempts (the first K, and
// on until one is clear of the limits and follows the whole path), the one
// that follows the most path points, then one clear of the limits, then
// the highest m.
int ExpectedChoice(const StartSearchResult& search) {
  const auto better = [](const StartAttempt& a, const StartAttempt& chosen) {
    if (a.followed != chosen.followed) return a.followed > chosen.followed;
    if (a.clear_of_limits != chosen.clear_of_limits) return a.clear_of_limits;
    return a.manipulability > chosen.manipulability;
  };
  int expected = -1;
  for (std::size_t i = 0; i < search.attempts.size(); ++i) {
    const StartAttempt& a = search.attempts[i];
    if (!a.converged) continue;
    if (expected < 0 || better(a, search.attempts[static_cast<std::size_t>(expected)])) {
      expected = static_cast<int>(i);
    }
  }
  return expected;
}

TEST(AutoStart, ChoosesTheHighestManipulabilityAmongTheFirstKConverged) {
  const Scenario scenario = LoadScenario(AutoFile());
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  for (int k : {1, 2, 4, 8}) {
    StartSearchOptions options;
    options.compare = k;
    const StartSearchResult search =
        SearchStart(instance.model, instance.rcm, scenario.solver, instance.path.front(), options);
    ASSERT_TRUE(search.found()) << "K = " << k;
    int converged = 0;
    bool any_clear = false;
    for (const StartAttempt& a : search.attempts) {
      EXPECT_EQ(a.clear_of_limits, ClearOfLimits(instance.model, a.q));
      converged += a.converged ? 1 : 0;
      any_clear |= a.converged && a.clear_of_limits;
    }
    EXPECT_TRUE(any_clear) << "K = " << k;
    EXPECT_GE(converged, k);
    EXPECT_TRUE(search.attempts.back().converged);
    EXPECT_EQ(search.chosen, ExpectedChoice(search)) << "K = " << k;
    EXPECT_EQ(search.best, search.chosen);
  }
}

// longthin_helix_rcm_auto: the highest-m of the first four converged starts
// has two joints within 0.4 % of their ranges of a limit, and hqp then
// stalled 19 of 20 points from it. The search goes on to a start clear of
// the limits, from which every point converges.
TEST(AutoStart, PrefersAStartClearOfTheJointLimits) {
  const Scenario scenario =
      LoadScenario(std::string(RCMIK_TEST_DATA_DIR) + "/longthin_helix_rcm_auto.yaml");
  const ScenarioInstance instance = InstantiateScenario(scenario);
  const StartSearchResult search =
      SearchStart(instance.model, instance.rcm, scenario.solver, instance.path.front());
  ASSERT_TRUE(search.found());
  // The first four converged attempts: none clear, the highest m near a limit.
  int converged = 0, highest = -1;
  for (std::size_t i = 0; i < search.attempts.size() && converged < 4; ++i) {
    const StartAttempt& a = search.attempts[i];
    if (!a.converged) continue;
    ++converged;
    EXPECT_FALSE(a.clear_of_limits) << "attempt " << i;
    if (highest < 0 ||
        a.manipulability > search.attempts[static_cast<std::size_t>(highest)].manipulability) {
      highest = static_cast<int>(i);
    }
  }
  ASSERT_EQ(converged, 4);
  EXPECT_NE(search.chosen, highest);
  const StartAttempt& chosen = search.attempts[static_cast<std::size_t>(search.chosen)];
  EXPECT_TRUE(chosen.clear_of_limits);
  EXPECT_TRUE(ClearOfLimits(instance.model, StartConfiguration(instance)));

  auto solver = CreateSolver("hqp");
  solver->Setup(instance.model, instance.rcm, scenario.solver);
  const TrackResult result = TrackPath(*solver, instance);
  EXPECT_EQ(result.summary.converged, result.summary.points);
}

// random06_helix_rcm_auto: the start the rule chose for the first point
// alone (the highest m; no converged start is clear of the limits, so the
// search ran all 16 attempts) follows the helix only part of the way, and
// every solver had converged 15 of its 40 points. With the
// path, the search ranks its starts by the points its IK follows from them
// and takes one that follows all of them; hqp then converges every point.
TEST(AutoStart, PrefersAStartThatFollowsThePath) {
  const Scenario scenario =
      LoadScenario(std::string(RCMIK_TEST_DATA_DIR) + "/random06_helix_rcm_auto.yaml");
  const ScenarioInstance instance = InstantiateScenario(scenario);
  const int rest = static_cast<int>(instance.path.size()) - 1;
  const StartSearchResult alone =
      SearchStart(instance.model, instance.rcm, scenario.solver, instance.path.front());
  const StartSearchResult search = SearchStart(instance.model, instance.rcm, scenario.solver,
                                               instance.path.front(), PathOptions(instance));
  ASSERT_TRUE(alone.found());
  ASSERT_TRUE(search.found());
  // The same attempts in the same order; the first point's choice follows
  // less of the path than the path's choice, which follows all of it.
  ASSERT_LT(static_cast<std::size_t>(alone.chosen), search.attempts.size());
  EXPECT_EQ(search.attempts[static_cast<std::size_t>(alone.chosen)].q,
            alone.attempts[static_cast<std::size_t>(alone.chosen)].q);
  EXPECT_LT(search.attempts[static_cast<std::size_t>(alone.chosen)].followed, rest);
  EXPECT_EQ(search.attempts[static_cast<std::size_t>(search.chosen)].followed, rest);
  EXPECT_EQ(search.chosen, ExpectedChoice(search));
  for (const StartAttempt& a : alone.attempts) EXPECT_EQ(a.followed, 0);

  const VectorX start = StartConfiguration(instance);
  EXPECT_EQ(start, search.attempts[static_cast<std::size_t>(search.chosen)].q);
  SolverSettings settings = scenario.solver;
  settings.manipulability = false;
  auto solver = CreateSolver("hqp");
  solver->Setup(instance.model, instance.rcm, settings);
  const TrackResult result = TrackPath(*solver, instance, start);
  EXPECT_EQ(result.summary.converged, result.summary.points);
}

// Each point of the path is followed with its own trocar (a moving one,
// rcm.motion): with the trocar 10 m away from the third point after the
// first on, every converged start follows exactly two points.
TEST(AutoStart, ThePathIsFollowedWithEachPointsTrocar) {
  const Scenario scenario = LoadScenario(AutoFile());
  const ScenarioInstance instance = InstantiateScenario(scenario, 6);
  StartSearchOptions options = PathOptions(instance);
  const Vector3 trocar = instance.rcm->p_trocar_B;
  options.trocars = {trocar, trocar, trocar + Vector3(10.0, 0.0, 0.0), trocar, trocar};
  ASSERT_EQ(options.trocars.size(), options.path.size());
  const StartSearchResult search =
      SearchStart(instance.model, instance.rcm, scenario.solver, instance.path.front(), options);
  ASSERT_TRUE(search.found());
  for (std::size_t i = 0; i < search.attempts.size(); ++i) {
    const StartAttempt& a = search.attempts[i];
    EXPECT_EQ(a.followed, a.converged ? 2 : 0) << "attempt " << i;
  }
  // The search's own trocar is the target's again for every attempt: the
  // same attempts converge as with a fixed trocar.
  const StartSearchResult fixed = SearchStart(instance.model, instance.rcm, scenario.solver,
                                              instance.path.front(), PathOptions(instance));
  for (std::size_t i = 0; i < std::min(search.attempts.size(), fixed.attempts.size()); ++i) {
    EXPECT_EQ(search.attempts[i].converged, fixed.attempts[i].converged) << "attempt " << i;
    EXPECT_EQ(search.attempts[i].q, fixed.attempts[i].q) << "attempt " << i;
  }
}

TEST(AutoStart, AnUnreachableTrocarIsAnInputErrorWithTheClosestAttempt) {
  Scenario scenario = LoadScenario(AutoFile());
  scenario.rcm->trocar = Vector3(3.0, 3.0, 3.0);  // no shaft reaches it with the tip on the path
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  const std::string message = InputErrorMessage([&] { StartConfiguration(instance); });
  EXPECT_THAT(message, HasSubstr(AutoFile() + ": start: auto: no start configuration found"));
  EXPECT_THAT(message, HasSubstr("with the shaft through the trocar"));
  EXPECT_THAT(message, HasSubstr("15 seeded restarts (seed 1)"));
  EXPECT_THAT(message, HasSubstr("pose error "));
  EXPECT_THAT(message, HasSubstr("RCM error "));
  const StartSearchResult search =
      SearchStart(instance.model, instance.rcm, scenario.solver, instance.path.front());
  EXPECT_FALSE(search.found());
  EXPECT_EQ(search.attempts.size(), 16u);
  EXPECT_FALSE(search.clock_cut);
  ASSERT_GE(search.best, 0);
}

// The search has a clock: past it no attempt starts and a running one stops
// (a 1000-joint chain's search had run for minutes, a helper's sweep).
TEST(AutoStart, TheSearchStopsAtItsClock) {
  Scenario scenario = LoadScenario(AutoFile());
  scenario.rcm->trocar = Vector3(3.0, 3.0, 3.0);  // unreachable: every attempt fails
  const ScenarioInstance instance = InstantiateScenario(scenario, 5);
  StartSearchOptions options;
  options.max_time_s = 0.0;
  const StartSearchResult search =
      SearchStart(instance.model, instance.rcm, scenario.solver, instance.path.front(), options);
  EXPECT_FALSE(search.found());
  EXPECT_TRUE(search.clock_cut);
  EXPECT_EQ(search.attempts.size(), 1u);  // the midpoints' attempt, stopped at once
  EXPECT_LE(search.attempts[0].iterations, 1);
}

// q0 and `start` must agree, in files (tests/problems/scenario_test.cc has the
// messages of every case) and in code-built scenarios.
class AutoStartKeys : public ::testing::Test {
 protected:
  static std::string Path(const std::string& name) {
    return (fs::path(::testing::TempDir()) / ("rcmik_auto_start_" + name + ".yaml")).string();
  }
  std::string Load(const std::string& name, const std::string& extra) {
    std::ifstream in(AutoFile());
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::string urdf = "urdf: ../../data/urdf/kc1.urdf";
    yaml.replace(yaml.find(urdf), urdf.size(),
                 "urdf: " + std::string(RCMIK_DATA_DIR) + "/urdf/kc1.urdf");
    const std::string file = Path(name);
    std::ofstream(file) << extra << yaml;
    return InputErrorMessage([&] { scenario_ = LoadScenario(file); });
  }
  Scenario scenario_;
};

TEST_F(AutoStartKeys, StartAutoIsAccepted) {
  EXPECT_EQ(Load("auto", "start: auto\n"), "<did not throw>");
  EXPECT_EQ(scenario_.start, StartMode::kAuto);
  EXPECT_EQ(StartConfiguration(InstantiateScenario(scenario_, 5)),
            StartConfiguration(InstantiateScenario(LoadScenario(AutoFile()), 5)));
}

TEST_F(AutoStartKeys, StartQ0OrFirstPointWithoutQ0NamesTheKey) {
  EXPECT_THAT(Load("q0", "start: q0\n"),
              HasSubstr(Path("q0") + ": q0: missing required key (start: q0 starts from q0"));
  EXPECT_THAT(Load("first_point", "start: first_point\n"),
              HasSubstr(Path("first_point") + ": q0: missing required key (start: first_point"));
  EXPECT_THAT(Load("bogus", "start: bogus\n"),
              HasSubstr(Path("bogus") +
                        ": start: unknown start 'bogus' (expected q0, first_point or auto)"));
  EXPECT_THAT(Load("auto_q0", "start: auto\nq0: [0, 0, 0, 0, 0, 0, 0, 0, 0]\n"),
              HasSubstr(Path("auto_q0") + ": q0: not used by start: auto"));
}

// The start solves the scenario's stack, not the paper's pose: a position
// stack on a 3-joint arm that cannot reach the target's orientation had
// failed `start: auto` and `first_point` on a pose error of 0.056.
TEST(AutoStart, APositionStackIsNotAskedForThePose) {
  Scenario scenario =
      LoadScenario(std::string(RCMIK_TEST_DATA_DIR) + "/three_joint_position_helix.yaml");
  for (const StartMode mode : {StartMode::kAuto, StartMode::kFirstPoint}) {
    if (mode == StartMode::kFirstPoint) {
      scenario.start = mode;
      scenario.q0 = VectorX::Zero(3);
    }
    const ScenarioInstance instance = InstantiateScenario(scenario);
    VectorX start;
    EXPECT_EQ(InputErrorMessage([&] { start = StartConfiguration(instance); }), "<did not throw>");
    if (start.size() != 3) continue;
    Data data(instance.model);
    ForwardKinematics(instance.model, data, start);
    const Vector3 tip =
        data.X_BF[static_cast<std::size_t>(instance.model.tip_frame())].translation();
    EXPECT_LT((tip - instance.path.front().translation()).norm(), scenario.solver.max_error);
    auto solver = CreateSolver("hqp");
    SetupForScenario(*solver, instance, instance.scenario.solver);
    EXPECT_EQ(TrackPath(*solver, instance, start).summary.converged, 10);
  }
}

TEST(AutoStart, CodeBuiltScenariosAreCheckedToo) {
  Scenario scenario = LoadScenario(AutoFile());
  scenario.start = StartMode::kQ0;
  EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(scenario); }),
              HasSubstr(AutoFile() + ": q0: missing required key (start: q0"));
  scenario.start = StartMode::kFirstPoint;
  EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(scenario); }),
              HasSubstr(AutoFile() + ": q0: missing required key (start: first_point"));
  scenario.start = StartMode::kAuto;
  scenario.q0 = VectorX::Zero(9);
  EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(scenario); }),
              HasSubstr(AutoFile() + ": q0: not used by start: auto"));
  // With q0 and start: q0 the start is q0 itself, as before.
  scenario.start = StartMode::kQ0;
  EXPECT_EQ(StartConfiguration(InstantiateScenario(scenario, 5)), scenario.q0);
}

}  // namespace
}  // namespace rcmik
