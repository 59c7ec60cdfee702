// hqp solves each level in qdot alone and only falls back to the slack
// formulation x = [u; s] (hierarchical_qp_solver.h) when a joint bound is
// active. Its steps must equal those of the slack formulation at every level,
// built here from the solver's own evaluation as the header states it and
// solved cold by a second Goldfarb-Idnani instance: on the paper's stack,
// with a distance constraint, and at configurations pressed against the joint
// limits, where the slack is non-zero (counted, so that the fallback is
// exercised: the test can fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/hqp/hierarchical_qp_solver.h"
#include "rcmik/solvers/qp/goldfarb_idnani.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

std::string ScenarioFile(const std::string& name) {
  return std::string(RCMIK_DATA_DIR) + "/scenarios/" + name + ".yaml";
}

// The cascade of the header in [u; s] at the solver's last evaluation;
// returns qdot and the largest |s_i| over the levels.
VectorX SlackCascade(const HierarchicalQpSolver& solver, double& max_slack) {
  const IkEvaluation& p = solver.evaluation();
  const Stack& stack = p.stack();
  const TaskGains& gains = p.settings().gains;
  const int n = p.num_joints();
  VectorX qdot_prev = VectorX::Zero(n), s_prev = VectorX::Zero(n);
  for (int k = 0; k < stack.num_levels(); ++k) {
    auto least_squares = [&](const StackTask& t, const IkEvaluation::TaskRows& rows, MatrixX& A,
                             VectorX& b) {
      const double w = std::sqrt(t.weight);
      if (t.task->kind() == TaskKind::kObjective) {
        A = (w * p.settings().dt) * rows.jacobian;
        b = VectorX::Constant(rows.value.size(), w * t.gain);
      } else {
        A = w * rows.jacobian;
        b = (-w * t.gain) * rows.value;
      }
    };
    bool rcm_only = true;
    for (const StackTask& t : stack.levels[k]) rcm_only &= t.task->type() == "rcm";
    MatrixX M = MatrixX::Identity(n, n) * (rcm_only ? gains.K_d1 : p.pose_damping());
    VectorX h = VectorX::Zero(n);
    MatrixX A;
    VectorX b;
    for (int i = 0; i < static_cast<int>(stack.levels[k].size()); ++i) {
      const StackTask& t = stack.levels[k][i];
      if (t.task->kind() == TaskKind::kInequality) continue;
      least_squares(t, p.level_rows(k, i), A, b);
      M += A.transpose() * A;
      h -= A.transpose() * b;
    }
    int rows = 0;
    for (const StackTask& t : stack.constraints) rows += t.task->rows();
    for (int j = 0; j < k; ++j) {
      for (const StackTask& t : stack.levels[j]) rows += t.task->rows();
    }
    QpProblem qp;
    qp.Resize(2 * n, rows);
    const double K_w = k == 0 ? gains.K_w1 : gains.K_w2;
    qp.H << M, M, M, M;
    qp.H.bottomRightCorner(n, n).diagonal().array() += K_w;
    qp.g << h, h;
    qp.lb.head(n) = p.velocity_lower();
    qp.ub.head(n) = p.velocity_upper();
    qp.lb.tail(n) = k == 0 ? VectorX::Constant(n, -kQpInfinity) : VectorX(s_prev.cwiseMin(0.0));
    qp.ub.tail(n) = k == 0 ? VectorX::Constant(n, kQpInfinity) : VectorX(s_prev.cwiseMax(0.0));
    int r = 0;
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i < static_cast<int>(stack.levels[j].size()); ++i) {
        least_squares(stack.levels[j][i], p.level_rows(j, i), A, b);
        qp.A.middleRows(r, A.rows()) << A, A;
        qp.lbA.segment(r, A.rows()) = A * qdot_prev;
        qp.ubA.segment(r, A.rows()) = A * qdot_prev;
        r += static_cast<int>(A.rows());
      }
    }
    for (int j = 0; j < static_cast<int>(stack.constraints.size()); ++j) {
      const IkEvaluation::TaskRows& c = p.constraint_rows(j);
      qp.A.middleRows(r, c.jacobian.rows()) << c.jacobian, c.jacobian;
      qp.lbA.segment(r, c.value.size()) = -stack.constraints[j].gain * c.value;
      qp.ubA.segment(r, c.value.size()).setConstant(kQpInfinity);
      r += static_cast<int>(c.value.size());
    }
    GoldfarbIdnaniSolver backend;
    QpSolution solution;
    EXPECT_EQ(backend.Solve(qp, solution), QpStatus::kOptimal) << "level " << k;
    qdot_prev = solution.x.head(n) + solution.x.tail(n);
    s_prev = solution.x.tail(n);
    max_slack = std::max(max_slack, s_prev.lpNorm<Eigen::Infinity>());
  }
  return qdot_prev;
}

TEST(HierarchicalQpSlack, StepsEqualTheSlackFormulation) {
  int slack_cases = 0, free_cases = 0;
  double largest_slack = 0.0;
  for (const char* name : {"kc2_helix_rcm", "iiwa_insertion_helix_rcm", "kc1_helix_sphere"}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    scenario.solver.manipulability = true;
    const ScenarioInstance instance = InstantiateScenario(scenario, 10);
    const Model& model = instance.model;
    const int n = model.num_joints();
    HierarchicalQpSolver hqp("hqp", HierarchicalQpSolver::Priorities::kStrict,
                             StackLayout::kTwoLevel);
    SetupForScenario(hqp, instance, instance.scenario.solver);
    VectorX qdot(n);
    for (int k = 0; k < 20; ++k) {
      VectorX q = testing::RandomConfiguration(model.lower_limits(), model.upper_limits(), 70 + k);
      if (k % 2 == 1) {
        // Half the joints at a limit, so that their bound on qdot is 0.
        for (int i = k % 3; i < n; i += 2) {
          q[i] = (i + k) % 4 < 2 ? model.lower_limits()[i] : model.upper_limits()[i];
        }
      }
      const Pose& target = instance.path[k % instance.path.size()];
      ASSERT_EQ(hqp.Step(target, q, qdot), StepStatus::kOk) << name << " q#" << k;
      double max_slack = 0.0;
      const VectorX reference = SlackCascade(hqp, max_slack);
      // s != 0 only where u is at its bound, so qdot leaves the bounds by |s|:
      // a step solved without slack there would differ by that much.
      const bool slack_used = max_slack > 1e-9;
      ++(slack_used ? slack_cases : free_cases);
      largest_slack = std::max(largest_slack, max_slack);
      EXPECT_LT((qdot - reference).lpNorm<Eigen::Infinity>(),
                1e-7 * std::max(1.0, reference.lpNorm<Eigen::Infinity>()))
          << name << " q#" << k << (slack_used ? " (slack)" : " (no slack)") << "\nhqp "
          << qdot.transpose() << "\nref " << reference.transpose();
    }
  }
  // Both branches ran.
  EXPECT_GT(slack_cases, 5);
  // Measured: 2.1e-5, 200 times the comparison tolerance.
  EXPECT_GT(largest_slack, 1e-5);
  EXPECT_GT(free_cases, 5);
}

}  // namespace
}  // namespace rcmik
