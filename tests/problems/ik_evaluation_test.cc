// IkEvaluation (rcmik/problems/ik_problem.h): what it reports (pose and RCM
// errors, m and its gradient) is read from the stack's own tasks where the
// stack has them and computed from the kinematics layer where it has not;
// both must agree with the kinematics layer computed directly, and the
// value-only evaluation (with_tasks false) with the full one.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>

#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/ik_problem.h"
#include "rcmik/problems/scenario.h"
#include "tests/support/data_files.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

using testing::ScenarioFile;

TaskSpec Spec(const char* type) {
  TaskSpec t;
  t.type = type;
  return t;
}

// The stacks: the paper's (rcm, pose and manipulability tasks read), one
// without any of them (all computed here), and one of reduced variants.
std::vector<Stack> Stacks(const ScenarioInstance& instance) {
  const Scenario& s = instance.scenario;
  const TaskBuildContext context{instance.model, s.rcm->shaft_from, s.rcm->shaft_to};
  const auto spec = Spec;
  std::vector<Stack> stacks;
  stacks.push_back(PaperStack(instance.model, s.rcm->shaft_from, s.rcm->shaft_to, s.solver));
  TaskSpec posture = spec("posture");
  posture.reference = s.q0;
  // A stack without the rcm task is refused where the context names the
  // shaft (BuildStack); the evaluation still reports the RCM.
  stacks.push_back(BuildStack({{posture}}, {}, TaskBuildContext{instance.model, "", ""}, s.solver));
  stacks.push_back(
      BuildStack({{spec("rcm")}, {spec("position")}, {spec("translational_manipulability")}}, {},
                 context, s.solver));
  return stacks;
}

// The paper's stack written out as a `tasks:` stack is PaperStack's, in
// each layout: the same types, weights (an entry's weight multiplies the
// type's K_t), gains and tolerances, so the solvers take the same steps
// (before, the written-out manipulability weighed 1 instead of K_t3).
TEST(Stacks, ThePaperStackWrittenOutIsThePaperStack) {
  for (const char* name : {"kc2_helix_rcm", "kc1_helix_rcm"}) {
    const ScenarioInstance instance = InstantiateScenario(LoadScenario(ScenarioFile(name)), 2);
    const Scenario& s = instance.scenario;
    const TaskBuildContext context{instance.model, s.rcm->shaft_from, s.rcm->shaft_to};
    const auto spec = Spec;
    const struct {
      StackLayout layout;
      std::vector<std::vector<TaskSpec>> levels;
    } cases[] = {
        {StackLayout::kTwoLevel, {{spec("rcm")}, {spec("pose"), spec("manipulability")}}},
        {StackLayout::kThreeLevel, {{spec("rcm")}, {spec("pose")}, {spec("manipulability")}}},
        {StackLayout::kWeighted, {{spec("rcm"), spec("pose"), spec("manipulability")}}},
    };
    for (const auto& c : cases) {
      const Stack paper =
          PaperStack(instance.model, s.rcm->shaft_from, s.rcm->shaft_to, s.solver, c.layout);
      const Stack written = BuildStack(c.levels, {}, context, s.solver);
      ASSERT_EQ(written.num_levels(), paper.num_levels()) << name;
      for (int k = 0; k < paper.num_levels(); ++k) {
        ASSERT_EQ(written.levels[k].size(), paper.levels[k].size()) << name;
        for (std::size_t i = 0; i < paper.levels[k].size(); ++i) {
          const StackTask& a = written.levels[k][i];
          const StackTask& b = paper.levels[k][i];
          EXPECT_EQ(a.task->type(), b.task->type()) << name;
          EXPECT_EQ(a.weight, b.weight) << name << " " << b.task->type();
          EXPECT_EQ(a.gain, b.gain) << name << " " << b.task->type();
          EXPECT_EQ(a.tolerance, b.tolerance) << name << " " << b.task->type();
        }
      }
    }
  }
}

TEST(IkEvaluation, ReportsWhatTheKinematicsLayerComputes) {
  for (const char* name : {"kc2_helix_rcm", "iiwa_insertion_helix_rcm"}) {
    const Scenario scenario = LoadScenario(ScenarioFile(name));
    const ScenarioInstance instance = InstantiateScenario(scenario, 3);
    const Model& model = instance.model;
    const int n = model.num_joints();
    Data data(model);
    Matrix6X J(6, n);
    ManipulabilityWorkspace mw(n);
    VectorX gradient(n);
    RcmState rcm_state(model);
    int stack_index = 0;
    for (const Stack& stack : Stacks(instance)) {
      const IkProblem problem(model, instance.rcm, scenario.solver, stack);
      IkEvaluation full(problem), value_only(problem);
      for (int k = 0; k < 5; ++k) {
        const VectorX q =
            testing::RandomConfiguration(model.lower_limits(), model.upper_limits(), 40 + k);
        const Pose& X_BEd = instance.path[k % instance.path.size()];
        const std::string where =
            std::string(name) + " stack " + std::to_string(stack_index) + " q#" + std::to_string(k);
        full.Evaluate(q, X_BEd);
        value_only.Evaluate(q, X_BEd, /*with_tasks=*/false);

        ForwardKinematics(model, data, q);
        FrameJacobian(model, data, model.tip_frame(), J);
        const double m = ManipulabilityAndGradient(J, ManipulabilityKind::kFull, mw, gradient);
        ASSERT_TRUE(ComputeRcm(model, data, *instance.rcm, rcm_state)) << where;
        const double pose_error = PoseError(data.X_BF[model.tip_frame()], X_BEd).norm();

        EXPECT_NEAR(full.pose_error(), pose_error, 1e-14) << where;
        EXPECT_NEAR(full.rcm_error(), rcm_state.segment_error, 1e-14) << where;
        // The RCM error is the trocar's distance to the shaft segment, here
        // by brute force: the nearest of 2001 points along it (1e-3 of its
        // length apart: within 5e-4 of its length).
        const Vector3 a = data.X_BF[instance.rcm->pre_frame].translation();
        const Vector3 b = data.X_BF[instance.rcm->post_frame].translation();
        double nearest = std::numeric_limits<double>::infinity();
        for (int t = 0; t <= 2000; ++t) {
          nearest =
              std::min(nearest, (a + (t / 2000.0) * (b - a) - instance.rcm->p_trocar_B).norm());
        }
        EXPECT_NEAR(full.rcm_error(), nearest, 5e-4 * (b - a).norm()) << where;
        EXPECT_LE(full.rcm_error(), nearest + 1e-14) << where;
        EXPECT_TRUE(full.rcm_state().J_rcm.isApprox(rcm_state.J_rcm, 1e-12)) << where;
        EXPECT_NEAR(full.manipulability(), m, 1e-12 * m) << where;
        EXPECT_TRUE(full.manipulability_gradient().isApprox(gradient, 1e-10)) << where;
        // The value-only evaluation: the same values and errors.
        EXPECT_EQ(value_only.pose_error(), full.pose_error()) << where;
        EXPECT_EQ(value_only.rcm_error(), full.rcm_error()) << where;
        EXPECT_EQ(value_only.manipulability(), full.manipulability()) << where;
        EXPECT_EQ(value_only.error_ratio(), full.error_ratio()) << where;
        EXPECT_EQ(value_only.Converged(), full.Converged()) << where;
        for (int l = 0; l < stack.num_levels(); ++l) {
          for (int i = 0; i < static_cast<int>(stack.levels[l].size()); ++i) {
            EXPECT_EQ(value_only.level_rows(l, i).value, full.level_rows(l, i).value) << where;
          }
        }
      }
      ++stack_index;
    }
  }
}

// An Evaluate at the q of the last one reuses its forward kinematics: every
// result must equal a fresh evaluation's, whatever the last call's target,
// trocar and flags were.
TEST(IkEvaluation, AtTheSameConfigurationEqualsAFreshEvaluation) {
  const Scenario scenario = LoadScenario(ScenarioFile("kc2_helix_rcm"));
  const ScenarioInstance instance = InstantiateScenario(scenario, 4);
  const Model& model = instance.model;
  const IkProblem problem(model, instance.rcm, scenario.solver);
  IkEvaluation reused(problem);
  const Vector3 moved_trocar = instance.rcm->p_trocar_B + Vector3(0.002, -0.001, 0.0);
  for (int k = 0; k < 6; ++k) {
    const VectorX q =
        testing::RandomConfiguration(model.lower_limits(), model.upper_limits(), 60 + k);
    const VectorX other =
        testing::RandomConfiguration(model.lower_limits(), model.upper_limits(), 160 + k);
    const Pose& first = instance.path[k % 4];
    const Pose& second = instance.path[(k + 1) % 4];
    const Vector3& trocar = k % 2 == 1 ? moved_trocar : instance.rcm->p_trocar_B;
    // At `other`, then at q value-only, then at q again with another target
    // (and trocar), tasks and objectives.
    reused.Evaluate(other, first);
    reused.Evaluate(q, first, /*with_tasks=*/false);
    reused.SetTrocar(trocar);
    reused.Evaluate(q, second);
    IkEvaluation fresh(problem);
    fresh.SetTrocar(trocar);
    fresh.Evaluate(q, second);
    const std::string where = "q#" + std::to_string(k);
    EXPECT_EQ(reused.pose_error(), fresh.pose_error()) << where;
    EXPECT_EQ(reused.rcm_error(), fresh.rcm_error()) << where;
    EXPECT_EQ(reused.manipulability(), fresh.manipulability()) << where;
    EXPECT_EQ(reused.manipulability_gradient(), fresh.manipulability_gradient()) << where;
    EXPECT_EQ(reused.velocity_lower(), fresh.velocity_lower()) << where;
    for (int l = 0; l < problem.stack().num_levels(); ++l) {
      for (int i = 0; i < static_cast<int>(problem.stack().levels[l].size()); ++i) {
        EXPECT_EQ(reused.level_rows(l, i).value, fresh.level_rows(l, i).value) << where;
        EXPECT_EQ(reused.level_rows(l, i).jacobian, fresh.level_rows(l, i).jacobian) << where;
      }
    }
    for (std::size_t f = 0; f < fresh.data().X_BF.size(); ++f) {
      EXPECT_EQ(reused.data().X_BF[f].matrix(), fresh.data().X_BF[f].matrix()) << where;
    }
  }
}

// Unconverged q's rank with the top level (the RCM) first: a q that keeps
// the shaft through the trocar with the pose 1.1 delta off beats one at the
// pose with the shaft 0.4 delta off, though its largest error ratio is the
// larger (the largest ratio alone had ranked ipopt's clock-cut iterates at
// unreachable points, 0.5-1.1 m off the trocar, ahead of their seeds; a
// helper's sweep). KC-1, the trocar on q0's shaft, q_b = q0 with joint_1
// turned by 0.05 rad, the target q_b's tip pose.
TEST(IkEvaluation, AnUnconvergedQThatKeepsTheTopLevelRanksFirst) {
  const Scenario scenario = LoadScenario(ScenarioFile("kc1_helix_rcm"));
  const ScenarioInstance instance = InstantiateScenario(scenario, 2);
  const Model& model = instance.model;
  Data data(model);
  RcmState state(model);
  ForwardKinematics(model, data, scenario.q0);
  RcmGeometry rcm = *instance.rcm;
  ASSERT_TRUE(ComputeRcm(model, data, rcm, state, /*with_jacobian=*/false));
  rcm.p_trocar_B = state.p_rcm_B;  // on q0's shaft
  VectorX q_b = scenario.q0;
  q_b[0] += 0.05;
  ForwardKinematics(model, data, q_b);
  const Pose target = data.X_BF[model.tip_frame()];
  const IkProblem problem(model, rcm, scenario.solver);
  IkEvaluation evaluation(problem);
  evaluation.Evaluate(scenario.q0, target, /*with_tasks=*/false);
  const Shortfall a = evaluation.shortfall();
  evaluation.Evaluate(q_b, target, /*with_tasks=*/false);
  const Shortfall b = evaluation.shortfall();
  EXPECT_EQ(a.top, 1.0);
  EXPECT_GT(b.top, 100.0);
  EXPECT_LT(b.largest, a.largest);  // the conflict: by the largest ratio, b was the closer
  EXPECT_TRUE(a < b);
}

}  // namespace
}  // namespace rcmik
