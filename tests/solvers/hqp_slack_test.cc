// hqp solves each level in qdot alone: with the slack eliminated (a
// piecewise quadratic in qdot) in the row space of its rows or by the normal
// equations, or with qdot within the joint bounds, and only falls back to
// the slack formulation x = [u; s] (hierarchical_qp_solver.h) where those
// do not apply. Its steps must equal those of the slack formulation at every
// level, built here from the solver's own evaluation as the header states it
// and solved cold by a second Goldfarb-Idnani instance: on the paper's
// stack, hqp3's, a free path, a distance constraint, at configurations
// pressed against the joint limits, where the slack is non-zero, and at the
// steps of tracked paths (counted, as are the ways the solver took, so that
// each is exercised: the test can fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/hqp/hierarchical_qp_solver.h"
#include "rcmik/solvers/qp/goldfarb_idnani.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/data_files.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

using testing::ScenarioFile;

// The cascade of the header in [u; s] at the solver's last evaluation;
// returns each level's qdot and the largest |s_i| over the levels.
std::vector<VectorX> SlackCascade(const HierarchicalQpSolver& solver, double& max_slack) {
  std::vector<VectorX> levels;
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
        // With the task's extra rows (Task::EvaluateExtra: the RCM past an end).
        const int extra = rows.extra_rows;
        A.resize(rows.jacobian.rows() + extra, n);
        A << w * rows.jacobian, w * rows.extra_jacobian.topRows(extra);
        b.resize(rows.value.size() + extra);
        b << (-w * t.gain) * rows.value, (-w * t.gain) * rows.extra_value.head(extra);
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
      HierarchicalQpSolver::AddNormalEquations(A, static_cast<int>(A.rows()), b, M, h);
    }
    int rows = 0;
    for (const StackTask& t : stack.constraints) rows += t.task->rows();
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i < static_cast<int>(stack.levels[j].size()); ++i) {
        rows += stack.levels[j][i].task->rows() + p.level_rows(j, i).extra_rows;
      }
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
    levels.push_back(qdot_prev);
  }
  return levels;
}

TEST(HierarchicalQpSlack, StepsEqualTheSlackFormulation) {
  int slack_cases = 0, free_cases = 0;
  double largest_slack = 0.0, largest_difference = 0.0;
  HierarchicalQpSolver::LevelCounts counts;
  // Compares every level of hqp's last Step (which wrote qdot) with the
  // [u; s] cascade, and adds the ways the Step solved its levels (the counts
  // since `before`) to `counts`; returns the cascade's largest |s|.
  auto check_step = [&](const HierarchicalQpSolver& hqp, const VectorX& qdot,
                        const HierarchicalQpSolver::LevelCounts& before,
                        const std::string& label) -> double {
    double max_slack = 0.0;
    const std::vector<VectorX> reference = SlackCascade(hqp, max_slack);
    EXPECT_EQ(hqp.num_solved_levels(), static_cast<int>(reference.size())) << label;
    if (hqp.num_solved_levels() != static_cast<int>(reference.size())) return max_slack;
    const bool slack_used = max_slack > 1e-9;
    // Every level, not only the last: a lower level's equality rows fix the
    // higher levels' task values but not their null-space motion.
    // Tolerance: the eliminated and the [u; s] forms round differently in
    // problems whose curvature spans K_w = 1e4 to K_d = 1e-9; measured
    // largest difference 3.5e-7 relative (4.1e-7 before the paths moved by
    // rounding at ab24f6c).
    for (int level = 0; level < static_cast<int>(reference.size()); ++level) {
      const double difference =
          (hqp.level_solution(level) - reference[level]).lpNorm<Eigen::Infinity>() /
          std::max(1.0, reference[level].lpNorm<Eigen::Infinity>());
      largest_difference = std::max(largest_difference, difference);
      EXPECT_LT(difference, 1e-6) << label << " level " << level
                                  << (slack_used ? " (slack)" : " (no slack)") << "\nhqp "
                                  << hqp.level_solution(level).transpose() << "\nref "
                                  << reference[level].transpose();
    }
    EXPECT_EQ(qdot, hqp.level_solution(hqp.num_solved_levels() - 1)) << label;
    const HierarchicalQpSolver::LevelCounts& after = hqp.level_counts();
    counts.row_space += after.row_space - before.row_space;
    counts.row_space_with_slack += after.row_space_with_slack - before.row_space_with_slack;
    counts.row_space_with_hold += after.row_space_with_hold - before.row_space_with_hold;
    counts.eliminated += after.eliminated - before.eliminated;
    counts.eliminated_with_slack += after.eliminated_with_slack - before.eliminated_with_slack;
    counts.eliminated_with_hold += after.eliminated_with_hold - before.eliminated_with_hold;
    counts.dual += after.dual - before.dual;
    return max_slack;
  };
  for (const auto& [name, layout] : {std::pair{"kc2_helix_rcm", StackLayout::kTwoLevel},
                                     std::pair{"iiwa_insertion_helix_rcm", StackLayout::kTwoLevel},
                                     std::pair{"kc1_helix_sphere", StackLayout::kTwoLevel},
                                     std::pair{"kc2_helix_rcm", StackLayout::kThreeLevel},
                                     std::pair{"kc2_lissajous", StackLayout::kThreeLevel},
                                     std::pair{"ur5e_wrist_lissajous", StackLayout::kTwoLevel}}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    scenario.solver.manipulability = true;
    const ScenarioInstance instance = InstantiateScenario(scenario, 10);
    const Model& model = instance.model;
    const int n = model.num_joints();
    HierarchicalQpSolver hqp("hqp", HierarchicalQpSolver::Priorities::kStrict, layout);
    VectorX qdot(n);
    for (int k = 0; k < 20; ++k) {
      // Set up afresh: no step skips the elimination after an earlier failure.
      SetupForScenario(hqp, instance, instance.scenario.solver);
      VectorX q = testing::RandomConfiguration(model.lower_limits(), model.upper_limits(), 70 + k);
      if (k % 2 == 1) {
        // Half the joints at a limit, so that their bound on qdot is 0.
        for (int i = k % 3; i < n; i += 2) {
          q[i] = (i + k) % 4 < 2 ? model.lower_limits()[i] : model.upper_limits()[i];
        }
      }
      const Pose& target = instance.path[k % instance.path.size()];
      ASSERT_EQ(hqp.Step(target, q, qdot), StepStatus::kOk) << name << " q#" << k;
      const double max_slack =
          check_step(hqp, qdot, {}, std::string(name) + " q#" + std::to_string(k));
      // s != 0 only where u is at its bound, so qdot leaves the bounds by |s|:
      // a step solved without slack there would differ by that much.
      ++(max_slack > 1e-9 ? slack_cases : free_cases);
      largest_slack = std::max(largest_slack, max_slack);
    }
  }
  // Along tracked paths, from each point's solution towards the next point
  // with a phase-2-sized objective target (Step asks for the whole gain
  // K_r3; phase 2 for a fraction tau of it, 0.002 to 0.01 on these paths):
  // the steps of a control loop, where most levels are solved in their row
  // space (a tool joint held at its limit below level 1 on the RCM paths),
  // and by the elimination where the rows are too many for that (KC-1's 9
  // joints: its pose levels).
  // Each path also with the row space off, so that the elimination meets
  // the held joints too.
  for (const auto& [name, layout, row_space] :
       {std::tuple{"kc2_helix_rcm", StackLayout::kTwoLevel, true},
        std::tuple{"iiwa_insertion_helix_rcm", StackLayout::kTwoLevel, true},
        std::tuple{"kc1_helix_rcm", StackLayout::kThreeLevel, true},
        std::tuple{"xarm7_wrist3_lissajous", StackLayout::kTwoLevel, true},
        std::tuple{"kc2_helix_rcm", StackLayout::kTwoLevel, false},
        std::tuple{"iiwa_insertion_helix_rcm", StackLayout::kTwoLevel, false},
        std::tuple{"xarm7_wrist3_lissajous", StackLayout::kTwoLevel, false}}) {
    Scenario scenario = LoadScenario(ScenarioFile(name));
    scenario.solver.manipulability = true;
    const ScenarioInstance instance = InstantiateScenario(scenario, 30);
    HierarchicalQpSolver hqp("hqp", HierarchicalQpSolver::Priorities::kStrict, layout);
    hqp.EnableRowSpace(row_space);
    SetupForScenario(hqp, instance, instance.scenario.solver);
    const TrackResult track = TrackPath(hqp, instance);
    SolverSettings settings = instance.scenario.solver;
    settings.gains.K_r3 *= 0.005;
    VectorX qdot(instance.model.num_joints());
    // One Setup for the whole path: the elimination starts each step from
    // the joints it held in the step before, as within a Solve.
    SetupForScenario(hqp, instance, settings);
    for (std::size_t i = 0; i + 1 < track.points.size(); ++i) {
      const HierarchicalQpSolver::LevelCounts before = hqp.level_counts();
      ASSERT_EQ(hqp.Step(instance.path[i + 1], track.points[i].q, qdot), StepStatus::kOk);
      check_step(hqp, qdot, before, std::string(name) + " point " + std::to_string(i));
    }
  }
  std::printf(
      "largest relative difference to the [u; s] cascade: %.3g; levels in their row space %ld "
      "(%ld with slack, %ld with a joint held at a bound); levels eliminated %ld (%ld with "
      "slack, %ld with a joint held), dual %ld\n",
      largest_difference, counts.row_space, counts.row_space_with_slack, counts.row_space_with_hold,
      counts.eliminated, counts.eliminated_with_slack, counts.eliminated_with_hold, counts.dual);
  // Both kinds of step ran.
  EXPECT_GT(slack_cases, 5);
  // Measured: 2.1e-5 or more, well above the comparison tolerance.
  EXPECT_GT(largest_slack, 1e-5);
  EXPECT_GT(free_cases, 5);
  // Every way a level is solved ran: in its row space and by the normal
  // equations with the slack eliminated, each with and without a joint
  // beyond its bound and with a joint held at a hard bound; and the dual
  // method.
  EXPECT_GT(counts.row_space, 5);
  EXPECT_GT(counts.row_space_with_slack, 5);
  EXPECT_GT(counts.row_space_with_hold, 5);
  EXPECT_GT(counts.row_space - counts.row_space_with_slack, 5);
  EXPECT_GT(counts.eliminated_with_slack, 5);
  EXPECT_GT(counts.eliminated_with_hold, 5);
  EXPECT_GT(counts.eliminated - counts.eliminated_with_slack, 5);
  EXPECT_GT(counts.dual, 5);
}

// The kernel that builds every level's M and h equals Eigen's products (to
// rounding), leaves M exactly symmetric, and reads only the first `rows` rows.
TEST(HierarchicalQpSlack, NormalEquationsEqualEigensProducts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int n : {1, 7, 12, 13}) {
    for (int rows : {1, 3, 6}) {
      MatrixX A = MatrixX::NullaryExpr(8, n, [&] { return uniform(rng); });
      VectorX b = VectorX::NullaryExpr(8, [&] { return uniform(rng); });
      MatrixX M = MatrixX::Identity(n, n) * 0.5;
      VectorX h = VectorX::NullaryExpr(n, [&] { return uniform(rng); });
      const MatrixX M_expected = M + A.topRows(rows).transpose() * A.topRows(rows);
      const VectorX h_expected = h - A.topRows(rows).transpose() * b.head(rows);
      HierarchicalQpSolver::AddNormalEquations(A, rows, b, M, h);
      EXPECT_LT((M - M_expected).lpNorm<Eigen::Infinity>(), 1e-14) << n << " x " << rows;
      EXPECT_LT((h - h_expected).lpNorm<Eigen::Infinity>(), 1e-14) << n << " x " << rows;
      EXPECT_TRUE(M.isApprox(M.transpose(), 0.0)) << n << " x " << rows;
    }
  }
}

}  // namespace
}  // namespace rcmik
