// Every registered solver on hostile inputs (issue 6, part 2): far, huge and
// non-finite targets, far trocars, singular and out-of-limit seeds, a shaft
// that coincides. Each Solve must end with a status, a finite q inside the
// joint limits, and within its time budget plus a generous slack (the slack
// checks that nothing hangs, not speed: the machine is shared and the test
// may run under sanitizers; speed is measured in bench/). TrackPath must
// restart after a failed point from the last converged configuration.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/problems/number.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/problems/stack.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"
#include "tests/hardening/hardening_support.h"
#include "tests/support/input_error_message.h"
#include "tests/support/shaft_distance.h"
#include "tests/support/stack_of_types.h"

namespace rcmik {
namespace {

using testing::DataFile;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Per-point budget of these tests, and the slack allowed on top of it.
constexpr double kBudgetMs = 5.0;
constexpr double kSlackMs = 500.0;

bool WithinLimits(const Model& model, const VectorX& q) {
  return q.size() == model.num_joints() && q.allFinite() &&
         (q.array() >= model.lower_limits().array()).all() &&
         (q.array() <= model.upper_limits().array()).all();
}

// One hostile input: a target and a seed for a scenario, possibly edited.
struct Hostile {
  std::string name;
  Pose target;
  VectorX seed;
};

class HostileInputs : public ::testing::TestWithParam<std::string> {
 protected:
  // kc2_helix_rcm with a short budget, optionally with the trocar moved.
  static ScenarioInstance Instance(const Vector3& trocar_offset = Vector3::Zero()) {
    Scenario scenario = LoadScenario(DataFile("scenarios/kc2_helix_rcm.yaml"));
    scenario.solver.max_time_ms = kBudgetMs;
    scenario.rcm->trocar += trocar_offset;
    return InstantiateScenario(scenario, 2);
  }

  // Solves every case with a fresh solver and checks status, q and time.
  void Check(const ScenarioInstance& instance, const std::vector<Hostile>& cases, bool must_fail) {
    auto solver = CreateSolver(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    for (const Hostile& c : cases) {
      SCOPED_TRACE(GetParam() + ": " + c.name);
      SolveResult result;
      solver->Solve(c.target, c.seed, result);
      if (must_fail) {
        EXPECT_NE(result.status, SolveStatus::kConverged) << result.message;
      }
      EXPECT_TRUE(WithinLimits(instance.model, result.q)) << result.q.transpose();
      EXPECT_TRUE(std::isfinite(result.manipulability));
      EXPECT_LT(result.solve_time_us, 1e3 * (kBudgetMs + kSlackMs));
      if (result.status == SolveStatus::kConverged) {  // Solve re-verified it by FK
        EXPECT_LT(result.pose_error, instance.scenario.solver.max_error);
        EXPECT_LT(result.rcm_error, instance.scenario.solver.rcm_error_max);
      }
    }
  }

  // Every case fails the same way: numerical_error with `message`, the seed returned unmoved.
  void ExpectRefused(const ScenarioInstance& instance, const std::vector<Hostile>& cases,
                     const std::string& message) {
    Check(instance, cases, /*must_fail=*/true);
    auto solver = CreateSolver(GetParam());
    solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
    for (const Hostile& c : cases) {
      SolveResult result;
      solver->Solve(c.target, c.seed, result);
      EXPECT_EQ(result.status, SolveStatus::kNumericalError) << c.name;
      EXPECT_THAT(result.message, HasSubstr(message)) << c.name;
      EXPECT_EQ(result.q, c.seed) << c.name;
    }
  }
};

// A target that the seed already meets, under a budget that is spent at
// once: every solver returns a q within the tolerances, and says converged
// or fallback, never time_budget or max_iterations (an NLP backend that
// keeps its seed when the clock stops had said time_budget at a point 4e-12
// from its target; a helper's sweep).
TEST_P(HostileInputs, ABudgetSpentAtTheTargetIsNotAFailure) {
  ScenarioInstance instance = Instance();
  Data data(instance.model);
  const VectorX& seed = instance.scenario.q0;
  ForwardKinematics(instance.model, data, seed);
  const Pose at_seed = data.X_BF[static_cast<std::size_t>(instance.model.tip_frame())];
  RcmGeometry rcm = *instance.rcm;
  RcmState state(instance.model);
  ASSERT_TRUE(ComputeRcm(instance.model, data, rcm, state));
  rcm.p_trocar_B = state.p_rcm_B;  // the trocar on the shaft at the seed
  for (const auto& [time_ms, iterations] : {std::pair{1e-6, 10000}, std::pair{1e4, 1}}) {
    SolverSettings settings = instance.scenario.solver;
    settings.max_time_ms = time_ms;
    settings.max_iterations = iterations;
    auto solver = CreateSolver(GetParam());
    solver->Setup(instance.model, rcm, settings);
    SolveResult result;
    solver->Solve(at_seed, seed, result);
    SCOPED_TRACE(GetParam() + " max_time_ms " + std::to_string(time_ms) + " max_iterations " +
                 std::to_string(iterations) + ": " + result.message);
    EXPECT_TRUE(result.status == SolveStatus::kConverged || result.status == SolveStatus::kFallback)
        << ToString(result.status);
    EXPECT_LT(result.pose_error, settings.max_error);
    EXPECT_LT(result.rcm_error, settings.rcm_error_max);
  }
}

TEST_P(HostileInputs, TargetsFarOutsideTheWorkspace) {
  const ScenarioInstance instance = Instance();
  const VectorX& q0 = instance.scenario.q0;
  std::vector<Hostile> cases;
  for (double distance : {3.0, 1e3, 1e6, 1e300}) {
    Pose far = instance.path[0];
    far.translation() += Vector3(distance, -distance, distance);
    cases.push_back({"translation +" + std::to_string(distance) + " m", far, q0});
  }
  Pose flipped = instance.path[0];  // reachable position, orientation turned by pi
  flipped.linear() = flipped.linear() * Eigen::AngleAxisd(M_PI, Vector3::UnitX()).matrix();
  cases.push_back({"orientation turned by pi", flipped, q0});
  Check(instance, cases, /*must_fail=*/false);
  cases.pop_back();
  Check(instance, cases, /*must_fail=*/true);
}

TEST_P(HostileInputs, NonFiniteTargetsAreANumericalError) {
  const ScenarioInstance instance = Instance();
  const VectorX& q0 = instance.scenario.q0;
  std::vector<Hostile> cases;
  for (double bad : {kNaN, kInf, -kInf}) {
    Pose translation = instance.path[0];
    translation.translation().y() = bad;
    Pose rotation = instance.path[0];
    rotation.linear()(2, 1) = bad;
    cases.push_back({"translation " + std::to_string(bad), translation, q0});
    cases.push_back({"rotation " + std::to_string(bad), rotation, q0});
  }
  ExpectRefused(instance, cases, "the target is not finite");
}

// On a non-finite target Solve returns the seed (finite and inside the
// limits here), so a controller applying result.q does not move.
TEST_P(HostileInputs, NonFiniteTargetReturnsTheSeed) {
  const ScenarioInstance instance = Instance();
  auto solver = CreateSolver(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  Pose target = instance.path[0];
  target.translation().x() = kNaN;
  SolveResult result;
  solver->Solve(target, instance.scenario.q0, result);
  EXPECT_EQ(result.status, SolveStatus::kNumericalError);
  EXPECT_EQ(result.q, instance.scenario.q0);
}

// A target that is not a rigid transform: its pose error is meaningless
// (scaled by 2, every solver had "converged" at 0 iterations), so Solve
// refuses it as a non-finite one, returning the seed.
TEST_P(HostileInputs, TargetWhoseRotationIsNotARotation) {
  const ScenarioInstance instance = Instance();
  Pose scaled = instance.path[0];
  scaled.linear() *= 2.0;
  Pose sheared = instance.path[0];
  sheared.linear()(0, 1) += 1e-3;
  Pose mirrored = instance.path[0];
  mirrored.linear().col(0) *= -1.0;
  Pose last_row = instance.path[0];
  last_row.matrix()(3, 0) = 0.5;
  const std::vector<Hostile> cases = {{"rotation scaled by 2", scaled, instance.scenario.q0},
                                      {"sheared by 1e-3", sheared, instance.scenario.q0},
                                      {"determinant -1", mirrored, instance.scenario.q0},
                                      {"last row not [0 0 0 1]", last_row, instance.scenario.q0}};
  ExpectRefused(instance, cases, "not a rigid transform");
  auto solver = CreateSolver(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  // Rounding within 1e-6 is a rotation.
  Pose rounded = instance.path[0];
  rounded.linear()(0, 1) += 1e-8;
  SolveResult result;
  solver->Solve(rounded, instance.scenario.q0, result);
  EXPECT_EQ(std::string(result.message).find("rigid"), std::string::npos) << result.message;
}

// The library's calls against their arguments (a helper's sweep of the C++
// API): a stack given to Setup must hold something to solve and the rcm
// task exactly when an RCM is given, on its shaft; Solve, Step and
// SetTrocar (and the problem, settings and evaluation) before Setup, Step with sizes other than the
// chain's and a non-finite trocar are InputErrors, not a crash or a "converged".
TEST_P(HostileInputs, CallsThatDoNotFitTheSetupAreRefused) {
  const ScenarioInstance instance = Instance();
  const SolverSettings& settings = instance.scenario.solver;
  const Model& model = instance.model;
  {
    auto solver = CreateSolver(GetParam());
    SolveResult result;
    VectorX qdot(model.num_joints());
    EXPECT_THAT(
        InputErrorMessage([&] { solver->Solve(instance.path[0], instance.scenario.q0, result); }),
        HasSubstr("Solve before Setup"));
    EXPECT_THAT(
        InputErrorMessage([&] { solver->Step(instance.path[0], instance.scenario.q0, qdot); }),
        HasSubstr("Step before Setup"));
    EXPECT_THAT(InputErrorMessage([&] { solver->SetTrocar(Vector3::Zero()); }),
                HasSubstr("SetTrocar before Setup"));
    // The accessors had dereferenced the empty problem (a segfault).
    EXPECT_THAT(InputErrorMessage([&] { solver->problem(); }), HasSubstr("problem() before Setup"));
    EXPECT_THAT(InputErrorMessage([&] { solver->settings(); }), HasSubstr("before Setup"));
    EXPECT_THAT(InputErrorMessage([&] { solver->evaluation(); }),
                HasSubstr("evaluation() before Setup"));
  }
  // A stack of these task types per level, on the shaft links from -> to ("" without an RCM).
  const auto stack = [&](const std::vector<std::vector<std::string>>& types,
                         const std::string& from, const std::string& to) {
    return testing::StackOfTypes(model, types, from, to, settings);
  };
  const auto setup = [&](const std::optional<RcmGeometry>& rcm, const Stack& tasks) {
    return InputErrorMessage([&] { CreateSolver(GetParam())->Setup(model, rcm, settings, tasks); });
  };
  const Stack paper = stack({{"rcm"}, {"pose"}}, "interface_link", "pitch_link_1");
  EXPECT_THAT(setup(instance.rcm, Stack{}), HasSubstr("the stack has no level"));
  Stack empty_level = paper;
  empty_level.levels.emplace_back();
  EXPECT_THAT(setup(instance.rcm, empty_level), HasSubstr("level 2 of the stack is empty"));
  EXPECT_THAT(setup(instance.rcm, stack({{"pose"}}, "", "")),
              HasSubstr("no level holds the 'rcm' task"));
  EXPECT_THAT(setup(std::nullopt, paper), HasSubstr("no RCM (trocar and shaft) is given"));
  EXPECT_THAT(setup(instance.rcm, stack({{"rcm"}, {"pose"}}, "interface_link", "pitch_link_2")),
              HasSubstr("(interface_link -> pitch_link_2) is not the RCM's given to Setup"));
  EXPECT_EQ(setup(instance.rcm, paper), "<did not throw>");
  // A stack built for another chain: its frame indices are that chain's.
  const Model kc1 = Model::FromUrdfFile(DataFile("urdf/kc1.urdf"), "base_link", "link_ee");
  TaskSpec pose;
  pose.type = "pose";
  const Stack kc1_stack = BuildStack({{pose}}, {}, TaskBuildContext{kc1, "", ""}, settings);
  EXPECT_THAT(InputErrorMessage([&] {
                CreateSolver(GetParam())->Setup(model, std::nullopt, settings, kc1_stack);
              }),
              HasSubstr("the stack was built for another chain (13 frames"));
  // ... or for the same joints cut at another tip (a helper's sweep: kc2 to
  // yaw_link on kc2 to link_ee converged 1.5 cm off, or read a frame past
  // the end).
  const Model short_kc2 = Model::FromUrdfFile(DataFile("urdf/kc2.urdf"), "base_link", "yaw_link");
  const Stack short_stack = BuildStack({{pose}}, {}, TaskBuildContext{short_kc2, "", ""}, settings);
  EXPECT_THAT(InputErrorMessage([&] {
                CreateSolver(GetParam())->Setup(model, std::nullopt, settings, short_stack);
              }),
              HasSubstr("the stack was built for another chain (14 frames, base_link ... "
                        "yaw_link) than Setup's (15 frames, base_link ... link_ee)"));
  // Entries put together by hand: no task, a weight or tolerance out of range.
  Stack no_task = paper;
  no_task.levels[1].emplace_back();
  EXPECT_THAT(setup(instance.rcm, no_task), HasSubstr("level 1, task 1 holds no task"));
  Stack nan_weight = paper;
  nan_weight.levels[1][0].weight = kNaN;
  EXPECT_THAT(setup(instance.rcm, nan_weight),
              HasSubstr("level 1, task 0 ('pose'): the weight must be finite and > 0"));
  Stack nan_tolerance = paper;
  nan_tolerance.levels[1][0].tolerance = kNaN;
  EXPECT_THAT(setup(instance.rcm, nan_tolerance),
              HasSubstr("level 1, task 0 ('pose'): the tolerance must be > 0"));
  // BuildStack's order rules hold for a stack put together by hand (a
  // helper's sweep: an equality among the constraints had been held as c >= 0
  // per row, a pose below a posture had stalled at a pose error of 0.19).
  Stack equality_constraint = paper;
  equality_constraint.constraints.push_back(paper.levels[1][0]);
  EXPECT_THAT(setup(instance.rcm, equality_constraint),
              HasSubstr("constraint 0: 'pose' is not an inequality"));
  TaskSpec rcm_entry, posture;
  rcm_entry.type = "rcm";
  posture.type = "posture";
  posture.reference = VectorX::Zero(model.num_joints());
  Stack below_posture =
      BuildStack({{rcm_entry}, {posture}}, {},
                 TaskBuildContext{model, "interface_link", "pitch_link_1"}, settings);
  below_posture.levels.push_back(paper.levels[1]);
  EXPECT_THAT(setup(instance.rcm, below_posture),
              HasSubstr("level 2, task 0: 'pose' is below a posture"));
  Stack below_objective = stack({{"rcm"}, {"manipulability"}}, "interface_link", "pitch_link_1");
  below_objective.levels.push_back(paper.levels[1]);
  EXPECT_THAT(setup(instance.rcm, below_objective),
              HasSubstr("level 2, task 0: 'pose' is below an objective"));
  // An RcmGeometry set by hand with frames off the chain (it had crashed,
  // thrown bad_alloc or converged 0.58 m off).
  for (const auto& [pre, post] : {std::pair{3, 99}, {3, 15}, {-1, 5}, {-5, -2}, {5, 5}, {6, 4}}) {
    RcmGeometry bad = *instance.rcm;
    bad.pre_frame = pre;
    bad.post_frame = post;
    EXPECT_THAT(InputErrorMessage([&] { CreateSolver(GetParam())->Setup(model, bad, settings); }),
                HasSubstr("are not two frames of the chain in order"))
        << pre << " " << post;
  }
  // A geometry resolved on another chain (KC-2 from its base) given with a
  // chain cut at another base: its indices name other links there (the
  // shaft had become pitch_link_1 - pitch_link_2 and the points converged).
  {
    const Model shorter = Model::FromUrdfFile(std::string(RCMIK_DATA_DIR) + "/urdf/kc2.urdf",
                                              "shoulder_link", "link_ee");
    EXPECT_THAT(InputErrorMessage(
                    [&] { CreateSolver(GetParam())->Setup(shorter, instance.rcm, settings); }),
                HasSubstr("the RCM was built for another chain"));
  }

  auto solver = CreateSolver(GetParam());
  solver->Setup(model, instance.rcm, settings);
  VectorX short_qdot(3);
  EXPECT_THAT(
      InputErrorMessage([&] { solver->Step(instance.path[0], instance.scenario.q0, short_qdot); }),
      HasSubstr("Step: q and qdot need 11 values"));
  EXPECT_THAT(InputErrorMessage([&] { solver->SetTrocar(Vector3(kNaN, 0.0, 0.0)); }),
              HasSubstr("the trocar is not finite"));
  // A step would overshoot a task (gain x dt > 1) or could cross a
  // constraint (damper x dt > 1): dt = 2 had stalled every point of
  // kc1_helix_rcm with the RCM 1 cm off, dt = 1.99 wqp's on kc2_helix_rcm.
  SolverSettings long_dt = settings;
  for (const double dt : {2.0, 1.0 + 1e-9}) {
    long_dt.dt = dt;
    EXPECT_THAT(
        InputErrorMessage([&] { CreateSolver(GetParam())->Setup(model, instance.rcm, long_dt); }),
        HasSubstr("level 0, task 0 ('rcm'): its gain x dt is 1 x " + FormatNumber(dt) +
                  ": each step would overshoot"));
  }
  long_dt.dt = 1.0;
  CreateSolver(GetParam())->Setup(model, instance.rcm, long_dt);  // a Newton step
  // Equality gains of 0.5: their 0.9 is within 1, the damper's 1.8 is not.
  long_dt.gains.K_r1 = long_dt.gains.K_r2 = 0.5;
  long_dt.dt = 1.8;
  const TaskBuildContext context{model, "interface_link", "pitch_link_1"};
  TaskSpec plane = TaskSpec{};
  plane.type = "distance";
  plane.frame = "link_ee";
  plane.plane = HalfSpace{Vector3(0.0, 0.0, -1.0), Vector3::UnitZ()};
  plane.damper = 1.0;
  TaskSpec rcm_spec, pose_spec;
  rcm_spec.type = "rcm";
  pose_spec.type = "pose";
  const Stack with_plane = BuildStack({{rcm_spec}, {pose_spec}}, {plane}, context, long_dt);
  EXPECT_THAT(InputErrorMessage([&] {
                CreateSolver(GetParam())->Setup(model, instance.rcm, long_dt, with_plane);
              }),
              HasSubstr("constraint 0 ('distance'): its damper x dt is 1 x 1.8"));
  // Step refuses a target Solve refuses: no motion (it had taken a step).
  Pose scaled = instance.path[0];
  scaled.linear() *= 3.0;
  VectorX qdot = VectorX::Constant(model.num_joints(), 1.0);
  EXPECT_EQ(solver->Step(scaled, instance.scenario.q0, qdot), StepStatus::kNumericalError);
  EXPECT_TRUE(qdot.isZero(0.0));
}

TEST_P(HostileInputs, TrocarFarFromAnyReachableShaft) {
  for (double distance : {1.0, 1e3, 1e6}) {
    const ScenarioInstance instance = Instance(Vector3(distance, distance, -distance));
    // The shaft is an infinite line (p_rcm is not bounded to the segment),
    // so even a far trocar may be met: a convergence must hold by FK.
    Check(instance,
          {{"trocar " + std::to_string(distance) + " m away", instance.path[0],
            instance.scenario.q0}},
          /*must_fail=*/false);
  }
}

// Seeds at singular configurations (stretched arm: q = 0, joints 1, 3, 5, 7
// aligned; aligned wrist: joint_6 = 0 at q0's elbow) and outside the limits.
TEST_P(HostileInputs, SingularAndOutOfLimitSeeds) {
  const ScenarioInstance instance = Instance();
  const int n = instance.model.num_joints();
  const VectorX stretched = VectorX::Zero(n);
  VectorX aligned_wrist = instance.scenario.q0;
  aligned_wrist[5] = 0.0;
  const VectorX beyond_limits = 10.0 * VectorX::Ones(n);
  const VectorX below_limits = -10.0 * VectorX::Ones(n);
  Check(instance,
        {{"stretched arm seed", instance.path[0], stretched},
         {"aligned wrist seed", instance.path[0], aligned_wrist},
         {"seed above every upper limit", instance.path[0], beyond_limits},
         {"seed below every lower limit", instance.path[0], below_limits}},
        /*must_fail=*/false);
}

// A model whose shaft frames always coincide (only a fixed joint without an
// offset between them): the RCM is undefined at every q. FromLinks refuses
// the links, and Setup a geometry set by hand on them (every solve had ended
// numerical_error; a helper's sweep).
TEST_P(HostileInputs, CoincidentShaftFramesAreRefused) {
  const Model model =
      Model::FromUrdfString(testing::CoincidentShaftUrdf(), "base", "tip", "coincident.urdf");
  EXPECT_THAT(InputErrorMessage([&] {
                RcmGeometry::FromLinks(model, "shaft_a", "shaft_b", Vector3(0.0, 0.05, 0.75));
              }),
              HasSubstr("have the same origin at every configuration"));
  RcmGeometry rcm;
  rcm.pre_frame = model.FrameIndex("shaft_a");
  rcm.post_frame = model.FrameIndex("shaft_b");
  rcm.p_trocar_B = Vector3(0.0, 0.05, 0.75);
  EXPECT_THAT(InputErrorMessage([&] { CreateSolver(GetParam())->Setup(model, rcm, {}); }),
              HasSubstr("have the same origin at every configuration"));
}

// tests/data/insertion_arm.urdf: its shaft frames coincide where the
// insertion joint (index 7) meets its lower limit.
struct InsertionArm {
  Model model = Model::FromUrdfFile(
      std::string(RCMIK_DATA_DIR) + "/../tests/data/insertion_arm.urdf", "base_link", "link_ee");
  // From a helper's sweep: wqp's steps from the seed press the insertion
  // joint onto that limit on their way to the target.
  RcmGeometry rcm =
      RcmGeometry::FromLinks(model, "interface_link", "ins_link",
                             Vector3(0.5546943460667644, 0.1305578236342508, 0.03773747932953331));
  VectorX seed = (VectorX(10) << 0.1, 0.8, 0.1, 1.6, 0.1, 0.7, 0.1, 0.2, 0.1, -0.1).finished();
  Pose target =
      Pose(Eigen::Translation3d(0.552336640365488, 0.12099122737242538, 0.11226433643001887) *
           Eigen::Quaterniond(0.06098486581593815, 0.005077510480615993, 0.9979095231231693,
                              0.020776156738490918)
               .normalized());
};

// A step that closes the shaft (the RCM undefined at the new q) is halved
// back toward where it started instead of ending the point
// numerical_error, and no differential solver ends numerical_error. The
// target asks the trocar past ins_link (the insertion stage, short of the
// tool's end): a conflict for this shaft, whose segment the strict solvers
// hold (stalled, the RCM met); with the trocar 10 % along the shaft from
// interface_link at the seed, wqp's soft trade walks the insertion onto
// the limit that closes the shaft and stops before it (it had ended
// numerical_error there, and before the RCM was measured to the segment it
// had "converged" with the trocar beyond ins_link). (With the trocar
// halfway, the RCM's third row past the shaft's end now holds wqp off that
// limit: rcm_task.h.)
TEST(ShaftThatCloses, AStepThatClosesTheShaftIsHalvedBack) {
  const InsertionArm arm;
  Data data(arm.model);
  ForwardKinematics(arm.model, data, arm.seed);
  const Vector3 p_pre = data.X_BF[arm.rcm.pre_frame].translation();
  const Vector3 p_post = data.X_BF[arm.rcm.post_frame].translation();
  const RcmGeometry near_pre = RcmGeometry::FromLinks(arm.model, "interface_link", "ins_link",
                                                      p_pre + 0.1 * (p_post - p_pre));
  RcmState rcm(arm.model);
  for (const char* name : {"hqp", "hqp3", "wqp", "nsp"}) {
    SolverSettings settings;
    settings.max_time_ms = 1000.0;  // iterations decide
    auto solver = CreateSolver(name);
    solver->Setup(arm.model, near_pre, settings);
    SolveResult result;
    solver->Solve(arm.target, arm.seed, result);
    EXPECT_NE(result.status, SolveStatus::kNumericalError) << name << ": " << result.message;
    EXPECT_TRUE(std::isfinite(result.rcm_error)) << name;
    ForwardKinematics(arm.model, data, result.q);
    ASSERT_TRUE(ComputeRcm(arm.model, data, near_pre, rcm)) << name;
    if (std::string(name) == "wqp") {
      EXPECT_EQ(result.status, SolveStatus::kStalled) << result.message;
      EXPECT_THAT(result.message, HasSubstr("closes the shaft"));
    } else {
      EXPECT_LE(rcm.segment_error, settings.rcm_error_max) << name;
    }
  }
}

// A chain with fewer joints (6: data/urdf/test_mixed.urdf) than the NLPs
// have equality constraints with an RCM (6 pose + 2 RCM): Setup may refuse
// it with an InputError (nlopt: SLSQP needs as many variables as
// equalities; ipopt, whose every solve ended with too few degrees of
// freedom, refuses it as well), otherwise Solve must give a status.
TEST_P(HostileInputs, ChainWithFewerJointsThanConstraints) {
  const Model model = Model::FromUrdfFile(DataFile("urdf/test_mixed.urdf"), "base", "tip");
  const VectorX q0 = VectorX::Zero(model.num_joints());
  Data data(model);
  ForwardKinematics(model, data, q0);
  const int pre = model.FrameIndex("l4"), post = model.FrameIndex("l6");
  const Vector3 trocar = 0.5 * (data.X_BF[pre].translation() + data.X_BF[post].translation());
  const RcmGeometry rcm = RcmGeometry::FromLinks(model, "l4", "l6", trocar);
  SolverSettings settings;
  settings.max_time_ms = kBudgetMs;
  auto solver = CreateSolver(GetParam());
  // nlopt and ipopt refuse it, and so may a solver built on them alone
  // (nlopt_restart; a race whose every member refuses: one member that takes
  // it races alone, docs/global_ik.md).
  const bool refuses = GetParam() == "nlopt" || GetParam() == "ipopt";
  try {
    solver->Setup(model, rcm, settings);
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(
                              ": the chain has 6 joints but the point NLP has 8 equality rows"));
    return;
  }
  EXPECT_FALSE(refuses) << "no InputError at Setup";
  Pose target = data.X_BF[model.tip_frame()];
  target.translation() += Vector3(0.0, 0.0, 0.01);
  SolveResult result;
  solver->Solve(target, q0, result);
  EXPECT_TRUE(WithinLimits(model, result.q));
  EXPECT_LT(result.solve_time_us, 1e3 * (kBudgetMs + kSlackMs));
}

// A path with a NaN point and an unreachable point in the middle: those two
// fail with a status, and tracking carries on from the last converged q.
TEST_P(HostileInputs, TrackingRecoversAfterFailedPoints) {
  Scenario scenario = LoadScenario(DataFile("scenarios/kc1_lissajous.yaml"));
  scenario.solver.max_time_ms = 1000.0;  // iterations decide, not the machine's load
  ScenarioInstance instance = InstantiateScenario(scenario, 8);
  auto solver = CreateSolver(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  const TrackResult reference = TrackPath(*solver, instance);
  instance.path[3].translation().x() = kNaN;
  instance.path[5].translation() += Vector3(5.0, 0.0, 0.0);
  solver = CreateSolver(GetParam());
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  const TrackResult result = TrackPath(*solver, instance);
  EXPECT_EQ(result.points[3].status, SolveStatus::kNumericalError);
  EXPECT_NE(result.points[5].status, SolveStatus::kConverged);
  EXPECT_EQ(result.summary.joint_limit_violations, 0);
  for (int i : {4, 6, 7}) {
    if (reference.points[i].status == SolveStatus::kConverged) {
      EXPECT_EQ(result.points[i].status, SolveStatus::kConverged) << "point " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, HostileInputs, ::testing::ValuesIn(SolverNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// ---- TrackPath's seeding, exactly: a scripted solver ----

// Records every seed; "converges" to a known q_i on every point except the
// failing ones, where it returns a different (in-limits) configuration.
class ScriptedSolver : public IkSolver {
 public:
  ScriptedSolver(std::vector<VectorX> answers, std::set<int> failing)
      : answers_(std::move(answers)), failing_(std::move(failing)) {}
  std::string_view name() const override { return "scripted"; }
  std::vector<VectorX> seeds;

 protected:
  void DoSetup() override {}
  StepStatus DoStep(Eigen::Ref<VectorX>) override { return StepStatus::kNumericalError; }
  void DoSolve(const Pose&, SolveResult& result) override {
    const int point = static_cast<int>(seeds.size());
    seeds.push_back(result.q);
    if (failing_.count(point)) {
      result.q = problem().model().lower_limits();  // a configuration far from the path
      result.status = SolveStatus::kMaxIterations;
      return;
    }
    result.q = answers_[point];
    result.status = SolveStatus::kConverged;
  }

 private:
  std::vector<VectorX> answers_;
  std::set<int> failing_;
};

// kc1_lissajous without its RCM (the scripted answers are exact for the pose
// alone), its path the tip poses of seven answers q_i = q0 + 0.01 (i + 1),
// tracked by a scripted solver that fails at points 0, 3 and 4.
struct ScriptedTrack {
  Scenario scenario;
  Model model;
  std::vector<VectorX> answers;
  std::vector<VectorX> seeds;
  TrackResult result;

  explicit ScriptedTrack(SeedingMode seeding)
      : scenario(LoadScenario(DataFile("scenarios/kc1_lissajous.yaml"))),
        model(Model::FromUrdfFile(scenario.chain.urdf, scenario.chain.base, scenario.chain.tip)) {
    scenario.rcm.reset();
    scenario.seeding = seeding;
    std::vector<Pose> path;
    Data data(model);
    for (int i = 0; i < 7; ++i) {
      answers.push_back(scenario.q0 + 0.01 * (i + 1) * VectorX::Ones(model.num_joints()));
      ForwardKinematics(model, data, answers.back());
      path.push_back(data.X_BF[model.tip_frame()]);
    }
    const ScenarioInstance instance{scenario, model, std::nullopt, path};
    ScriptedSolver solver(answers, /*failing=*/{0, 3, 4});
    solver.Setup(instance.model, instance.rcm, scenario.solver);
    result = TrackPath(solver, instance);
    seeds = solver.seeds;
  }
};

TEST(TrackPathSeeding, AFailedPointIsNotUsedAsTheNextSeed) {
  const ScriptedTrack track(SeedingMode::kPrevious);
  const std::vector<VectorX>& answers = track.answers;
  const VectorX& q0 = track.scenario.q0;
  ASSERT_EQ(track.seeds.size(), 7u);
  // Point 0 fails: point 1 starts from q0 again; 3 and 4 fail: 4 and 5 start from q_2.
  const std::vector<VectorX> expected = {q0,         q0,         answers[1], answers[2],
                                         answers[2], answers[2], answers[5]};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(track.seeds[i], expected[i]) << "point " << i;
  EXPECT_EQ(track.result.summary.converged, 4);
  EXPECT_EQ(track.result.summary.joint_limit_violations, 0);
}

// A point that ends where the RCM is undefined (a scripted answer with the
// insertion joint at the limit that closes the shaft) is counted apart: the
// RCM error's average and maximum are over the other points. Its status is
// numerical_error whatever the solver said (point 3 fails max_iterations at
// the lower limits, where the shaft is closed too).
// The RCM error measures the trocar to the shaft segment; a trocar on the
// shaft's line 5 cm beyond p_post is met by the tool's wrist, not its shaft:
// such points had "converged" (the error measured to the line, eq. 17) with
// nothing to tell them from a trocar on the shaft but this count (a helper's
// sweep). Now the strict solver pulls the shaft over the trocar, and no
// point counts as converged while the trocar is beyond it.
TEST(TrackPathSummary, PointsWhoseTrocarIsBeyondTheShaftAreCounted) {
  Scenario scenario = LoadScenario(DataFile("scenarios/kc1_helix_rcm.yaml"));
  scenario.solver.max_time_ms = 1e5;
  const ScenarioInstance instance = InstantiateScenario(scenario, 4);
  auto solver = CreateSolver("hqp");
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  const TrackResult on_shaft = TrackPath(*solver, instance);
  EXPECT_EQ(on_shaft.summary.rcm_beyond_shaft_points, 0);
  for (const PointRecord& p : on_shaft.points) {
    EXPECT_TRUE(p.shaft_fraction >= 0.0 && p.shaft_fraction <= 1.0) << p.shaft_fraction;
  }

  // The tip held where it is at q0, with the trocar on the shaft's line 5 cm
  // beyond p_post: at q0 the RCM error is those 5 cm.
  Data data(instance.model);
  ForwardKinematics(instance.model, data, instance.scenario.q0);
  const Vector3 pre = data.X_BF[static_cast<std::size_t>(instance.rcm->pre_frame)].translation();
  const Vector3 post = data.X_BF[static_cast<std::size_t>(instance.rcm->post_frame)].translation();
  scenario.rcm->trocar = post + 0.05 * (post - pre).normalized();
  scenario.start = StartMode::kQ0;
  RcmGeometry beyond_rcm = *instance.rcm;
  beyond_rcm.p_trocar_B = scenario.rcm->trocar;
  RcmState state(instance.model);
  ASSERT_TRUE(ComputeRcm(instance.model, data, beyond_rcm, state));
  EXPECT_LT(state.error, 1e-12);  // on the line
  EXPECT_NEAR(state.segment_error, 0.05, 1e-12);
  const Pose tip = data.X_BF[static_cast<std::size_t>(instance.model.tip_frame())];
  const ScenarioInstance held{scenario, instance.model, beyond_rcm, std::vector<Pose>(3, tip)};
  solver->Setup(held.model, held.rcm, held.scenario.solver);
  const TrackResult beyond = TrackPath(*solver, held);
  int beyond_points = 0;
  for (const PointRecord& p : beyond.points) {
    // The reported RCM error is the FK distance from the trocar to the segment.
    EXPECT_NEAR(p.rcm_error_m, testing::TrocarToShaftSegment(instance.model, beyond_rcm, p.q),
                1e-12);
    // The strict solver's top level: the shaft, not its line, over the trocar.
    EXPECT_LE(p.rcm_error_m, scenario.solver.rcm_error_max);
    const bool met = p.status == SolveStatus::kConverged || p.status == SolveStatus::kFallback;
    if (met) {
      EXPECT_LE(p.shaft_fraction, 1.0 + 1e-5 / (post - pre).norm()) << p.shaft_fraction;
    }
    // Counted: a trocar past p_post by more than the RCM tolerance.
    const double past_post = (p.shaft_fraction - 1.0) * (post - pre).norm();
    beyond_points += past_post > scenario.solver.rcm_error_max ? 1 : 0;
  }
  EXPECT_EQ(beyond.summary.rcm_beyond_shaft_points, beyond_points);
}

// A scenario on the insertion arm from its seed, for the scripted solver's
// answers (targets: arm.target at every point).
Scenario ScriptedScenario(const InsertionArm& arm) {
  Scenario scenario;
  scenario.name = "insertion_arm";
  scenario.start = StartMode::kQ0;
  scenario.q0 = arm.seed;
  scenario.rcm = RcmSpec{arm.rcm.p_trocar_B, "interface_link", "ins_link", std::nullopt};
  return scenario;
}

TEST(TrackPathSummary, PointsWithoutAnRcmAreCountedApart) {
  const InsertionArm arm;
  const Scenario scenario = ScriptedScenario(arm);
  VectorX closed = arm.seed;
  closed[7] = 0.0;  // the insertion joint at its lower limit: the shaft frames coincide
  const std::vector<VectorX> answers = {arm.seed, closed, arm.seed, arm.seed};
  const ScenarioInstance instance{scenario, arm.model, arm.rcm, std::vector<Pose>(4, arm.target)};
  ScriptedSolver solver(answers, /*failing=*/{3});
  solver.Setup(instance.model, instance.rcm, scenario.solver);
  const TrackResult result = TrackPath(solver, instance);
  ASSERT_EQ(result.points.size(), 4u);
  for (const int i : {1, 3}) {
    EXPECT_EQ(result.points[i].status, SolveStatus::kNumericalError) << i;  // Solve's FK check
    EXPECT_EQ(result.points[i].rcm_error_m, kInf) << i;
  }
  const TrackSummary& s = result.summary;
  EXPECT_EQ(s.rcm_undefined_points, 2);
  EXPECT_TRUE(std::isfinite(s.avg_rcm_error_m));
  EXPECT_DOUBLE_EQ(s.avg_rcm_error_m,
                   0.5 * (result.points[0].rcm_error_m + result.points[2].rcm_error_m));
  EXPECT_DOUBLE_EQ(s.max_rcm_error_m,
                   std::max(result.points[0].rcm_error_m, result.points[2].rcm_error_m));
}

// The largest joint motion between consecutive points is reported, with
// the point it ends at, whatever the points' statuses.
TEST(TrackPathSummary, TheLargestJointStepIsReported) {
  const InsertionArm arm;
  const Scenario scenario = ScriptedScenario(arm);
  VectorX swung = arm.seed;
  swung[1] += 0.3;
  VectorX turned = swung;
  turned[3] -= 0.7;
  const std::vector<VectorX> answers = {arm.seed, swung, turned, turned};
  const ScenarioInstance instance{scenario, arm.model, arm.rcm, std::vector<Pose>(4, arm.target)};
  ScriptedSolver solver(answers, /*failing=*/{});
  solver.Setup(instance.model, instance.rcm, scenario.solver);
  const TrackResult result = TrackPath(solver, instance);
  EXPECT_NEAR(result.summary.max_joint_step, 0.7, 1e-12);
  EXPECT_EQ(result.summary.max_joint_step_point, 2);
}

// `seeding: predicted` predicts only from two consecutive points that met
// the tolerances; after a failed point it seeds as `previous` until two more
// have.
TEST(TrackPathSeeding, APredictionUsesTwoConsecutiveConvergedPoints) {
  const ScriptedTrack track(SeedingMode::kPredicted);
  const std::vector<VectorX>& answers = track.answers;
  const VectorX& q0 = track.scenario.q0;
  ASSERT_EQ(track.seeds.size(), 7u);
  // Points 1 and 2 met: point 3 starts from q_2 moved by the pose part of
  // q_2 - q_1 (10 joints, 6 pose rows: shorter than the motion, not zero).
  const VectorX predicted_motion = track.seeds[3] - answers[2];
  const VectorX motion = answers[2] - answers[1];
  EXPECT_GT(predicted_motion.norm(), 0.1 * motion.norm());
  EXPECT_LT(predicted_motion.norm(), motion.norm() * (1.0 - 1e-3));
  // The failures at 3 and 4 reset it: 4, 5 from q_2, 6 from q_5 unpredicted.
  const std::vector<VectorX> unpredicted = {q0,         q0,         answers[1], answers[2],
                                            answers[2], answers[2], answers[5]};
  for (int i : {0, 1, 2, 4, 5, 6}) EXPECT_EQ(track.seeds[i], unpredicted[i]) << "point " << i;
  EXPECT_EQ(track.result.summary.converged, 4);
}

}  // namespace
}  // namespace rcmik
