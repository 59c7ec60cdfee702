// `hqp` / `hqp3`: the strict hierarchical QP cascade of the paper (eqs. 1-7)
// over any task stack (rcmik/problems/stack.h), and `wqp`, every task of the stack
// in one weighted QP (soft priorities, a single level).
//
// Variables per level: x = [u; s] with qdot = u + s, where u is boxed by the
// joint bounds (eq. 17 and v_max) and s is the joint-limit slack w of eqs.
// 18-19 (one signed slack per joint: the part of qdot beyond its bounds).
// Level k solves
//   min  sum_{t in k} K_t/2 |J_t qdot - b_t|^2 + K_dk/2 |qdot|^2 + K_wk/2 |s|^2
//   s.t. lb <= u <= ub
//        J_t qdot = J_t qdot*_{k-1}      every equality/objective task t of levels < k
//        J_i qdot >= -K_i c_i            every inequality task of levels <= k and
//                                        every constraint (velocity damper)
//        min(0, s*_{k-1}) <= s <= max(0, s*_{k-1})   (k > 1)
// with b_t = -K_r c_t for an equality task (c = 0 wanted; its rows with those
// Task::EvaluateExtra adds at q, e.g. the RCM's third past its shaft's end,
// so that the levels' row counts vary with q) and b_t = tau K_r for
// an objective (eq. 13 on log m; tau = IkSolver::objective_scale(), phase
// 2's trust region). So a lower level can never change what a
// higher level achieved, slacks and inequalities included: each level's
// optimum is kept as equality rows (eq. 5's null-space constraint, written on
// the task values) and its slack as a bound. An inequality task is hard from
// its own level on (no slack of its own: a level whose inequalities cannot be
// met with the levels above it keeps the level above's step). Level 1 uses
// K_w1, lower levels K_w2. A level of RCM tasks only is damped with K_d1,
// every other level with the pose's damping in the paper's layout (K_d2 with
// an RCM, K_d1 without), so wqp and hqp3 take hqp's steps on the paper's
// stack. Objective tasks (manipulability) take part only in the steps of the
// optimisation phase (IkSolver::optimising()); by BuildStack's rule they are
// in the last levels. A level that holds every objective and nothing else
// (hqp3's last) adds dt^2 B to its objective, B the phase's secant model of
// -Hess of the objectives (IkSolver::objective_curvature(), SecantModel):
// its step in the null space of the levels above is then quasi-Newton.
// The QP backend is the in-house Goldfarb-Idnani solver
// (rcmik/solvers/qp/), warm-started per level.
//
// Every level is solved first with the slack eliminated. For a fixed qdot
// the best split is u = clamp(qdot) to the joint bounds [lb, ub], so the
// level is
//   min 1/2 qdot^T M qdot + h^T qdot + K_wk/2 dist(qdot, [lb, ub])^2
// over qdot within the bounds widened by the slack range above (none at
// level 1), with the same rows: a convex, piecewise quadratic problem in n
// variables. Its pieces are the sets of joints beyond a bound; on a piece,
// +K_wk on those joints' diagonal (and -K_wk times the bound in h) make it a
// QP, solved with its inequalities dropped. A solution that lies on its own
// piece is the level's optimum (the penalty is C^1, so the piece's KKT
// conditions are the level's); otherwise the piece is updated to where the
// solution lies and solved again (at most kMaxPieces times), starting at
// level 1 from the last step's piece (none at the first step of a Solve)
// and below from the piece of the level above. Below level 1 the widened
// bounds are hard: a joint whose solution crosses one is held on it
// (x_j = bound exactly) and released again if its bound's multiplier, read
// off the piece's stationarity, has the wrong sign; a level starts from the
// joints it held in the last step (none at the first step of a Solve), so
// a joint resting at its position limit (a tool joint on the RCM paths)
// costs no extra pass.
//
// A piece's QP is solved one of two ways (the same optimum):
// - In the row space of the level's rows, where no inequality row applies,
//   no curvature model is added at the level and the rows (the level's
//   least-squares rows A, m_A of them, and the equality rows C of the levels
//   above, m_C) are fewer than the joints:
//   with D = K_d I + K_w on the piece's joints, the optimum is
//   x = D^-1 (r + A^T y - C^T l), y = b - A x, from the (m_A + m_C) square
//   system of SolvePieceInRowSpace (2 x 2 for the RCM level instead of the
//   n x n normal equations). Held joints are fixed in it.
// - Otherwise by the normal equations M and the equality-only shortcut
//   (EqualityQpShortcut, rcmik/solvers/qp/equality_qp.h: one Cholesky
//   factorisation and the Schur complement of the equality rows), a held
//   joint's row and column of the piece's QP replaced by x_j = bound and its
//   coupling moved into g and the row bounds.
//
// Where the shortcut declines (an inequality is active) or the pieces and
// holds do not settle, the level goes to the Goldfarb-Idnani solver,
// and after such a failure its next 1, 2, 4, ... kMaxSkippedSteps steps go
// there directly. It solves the level in qdot alone (lb <= qdot <= ub,
// s = 0) where that is the level's solution exactly: when every level above
// had s = 0 (the bounds then fix s = 0) or, at level 1, when no joint bound
// is active there (the gradient in s equals the one in u, which is zero, so
// s = 0 satisfies the KKT conditions of the strictly convex level); otherwise
// in [u; s]. After a step whose level 1 had slack, the next step's level 1
// goes to [u; s] directly.
#pragma once

#include <vector>

#include "rcmik/solvers/qp/equality_qp.h"
#include "rcmik/solvers/qp/goldfarb_idnani.h"
#include "rcmik/solvers/solver.h"

namespace rcmik {

class HierarchicalQpSolver : public IkSolver {
 public:
  enum class Priorities { kStrict, kWeighted };

  // `layout`: how the paper's tasks are arranged when the scenario gives no
  // stack. A weighted solver merges every level of a given stack into one.
  HierarchicalQpSolver(std::string_view name, Priorities priorities, StackLayout layout);
  std::string_view name() const override { return name_; }
  bool strict_priorities() const override { return priorities_ == Priorities::kStrict; }
  StackLayout default_layout() const override { return layout_; }

  // The paper's two levels: RCM, then pose + manipulability.
  static std::unique_ptr<IkSolver> TwoLevel();
  // Three levels: RCM > pose > manipulability.
  static std::unique_ptr<IkSolver> ThreeLevel();
  // One weighted QP with every task (soft priorities).
  static std::unique_ptr<IkSolver> Weighted();

  // After a Step: the number of levels solved, and the qdot of each level
  // (the strictness test compares task residuals across levels).
  int num_solved_levels() const { return solved_levels_; }
  // How the levels have been solved since Setup: with the slack eliminated
  // in their row space and by the normal equations (each: of which with a
  // joint beyond its bound, and with a joint held at a hard bound), and by
  // the dual method.
  struct LevelCounts {
    long row_space = 0, row_space_with_slack = 0, row_space_with_hold = 0, eliminated = 0,
         eliminated_with_slack = 0, eliminated_with_hold = 0, dual = 0;
  };
  const LevelCounts& level_counts() const { return level_counts_; }
  // Off: no level is solved in its row space, every one by the normal
  // equations (for tests and A/B measurements of the two; on by default).
  void EnableRowSpace(bool on) { row_space_enabled_ = on; }
  const VectorX& level_solution(int level) const { return level_qdot_[level]; }

  // M += A^T A and h -= A^T b over the first `rows` rows of A (column-major,
  // n columns): eq. 1's normal equations of one task, as every level builds
  // them. A reference built with them has the solver's M bit for bit: the
  // null-space step of an RCM-only level is fixed by K_d1 alone, so another
  // rounding of M moves it by up to 1e-5 relative (hqp_slack_test).
  static void AddNormalEquations(const MatrixX& A, int rows, const VectorX& b, MatrixX& M,
                                 VectorX& h);

 protected:
  void DoSetup() override;
  StepStatus DoStep(Eigen::Ref<VectorX> qdot) override;
  bool LevelStep(int k, Eigen::Ref<VectorX> qdot_levels) const override;
  void OnSolveStart() override;
  Stack Arrange(Stack stack) const override;
  // A level of objectives alone (hqp3's last), the only one with objectives.
  bool UsesObjectiveCurvature() const override { return curvature_level_ >= 0; }

 private:
  // In this step: objectives only while optimising.
  bool Active(const StackTask& t) const {
    return t.task->kind() != TaskKind::kObjective || optimising();
  }
  // Rows of an equality or objective task weighted by sqrt(K_t), into A (and
  // b, if not null) from `row` on; returns their number.
  // `sign` -1 loads the rows negated (the equality rows of W = [A; -C]).
  int LoadLeastSquares(int level, int index, MatrixX& A, VectorX* b, int row,
                       double sign = 1.0) const;
  // Level k with the slack eliminated (header); true: level_qdot_[k] and
  // slack_[k] hold its optimum. Each piece's QP is solved by the shortcut
  // (reduced_problem_[k], M_, h_ loaded) or, with `row_space`, in the row
  // space of the level's rows (LoadRowSpace(k) done).
  bool SolveEliminated(int k, double K_w, bool row_space);
  // Loads level k's least-squares rows and the equality rows of the levels
  // above into row_W_ / row_rhs_ (and row_WT_) if the level can be solved
  // in their row space (no inequality row applies, fewer rows than joints,
  // no curvature model at this level, no dual-method backoff); false
  // otherwise.
  bool LoadRowSpace(int k);
  // One piece of level k in the row space: with D = K_d I + K_w on the
  // piece's joints, r = K_w times their bounds, W = [A; -C] the loaded rows
  // and the held joints fixed at hold_value,
  //   (diag(I, 0) + W D^-1 W^T) v = [b; -d] - W z,   x = z + D^-1 W^T v
  // (z: hold_value on held joints, D^-1 r elsewhere), the KKT conditions of
  // min 1/2 |A x - b|^2 + 1/2 x^T D x - r^T x s.t. C x = d with v = [b - A x;
  // the multipliers of C]. Writes row_x_; false if the rows are dependent.
  bool SolvePieceInRowSpace(int k, double K_w, const Eigen::VectorXi& piece,
                            const Eigen::VectorXi& held, const VectorX& hold_value);
  // The gradient of that piece's Lagrangian in the held joint j.
  double HeldGradientInRowSpace(int k, double K_w, const Eigen::VectorXi& piece, int j) const;
  // Pieces tried per level and step before the dual method takes over.
  static constexpr int kMaxPieces = 3;
  // After a level's pieces did not settle, its next 1, 2, 4, ... (at most
  // kMaxSkippedSteps) steps go to the dual method directly (a point pressed
  // against its limits, e.g. a pose it cannot reach, would otherwise try
  // them in vain at every step); one that settles resets this.
  static constexpr int kMaxSkippedSteps = 16;

  std::string name_;
  Priorities priorities_;
  StackLayout layout_;

  std::vector<GoldfarbIdnaniSolver> qp_;  // one per level, in [u; s]
  std::vector<QpProblem> problem_;
  std::vector<QpSolution> solution_;
  std::vector<GoldfarbIdnaniSolver> reduced_qp_;  // one per level, in qdot
  std::vector<EqualityQpShortcut> shortcut_;      // one per level, in qdot
  std::vector<QpProblem> reduced_problem_;
  std::vector<int> reduced_rows_;  // per level: the rows of reduced_problem_ written last
  std::vector<QpSolution> reduced_solution_;
  std::vector<VectorX> level_qdot_;
  std::vector<VectorX> slack_;  // s of each level's solution (0 from the reduced one)
  std::vector<QpProblem> eliminated_problem_;  // one per level, in qdot (SolveEliminated)
  std::vector<QpSolution> eliminated_solution_;
  // SolveEliminated's piece per level: +1 / -1 for a joint beyond its upper /
  // lower bound, else 0.
  std::vector<Eigen::VectorXi> piece_;
  // SolveEliminated's held joints per level: +1 / -1 for a joint held at its
  // upper / lower hard bound (the joint bound widened by the slack range
  // above), else 0; kept from step to step within a Solve.
  std::vector<Eigen::VectorXi> held_;
  std::vector<int> num_held_;           // per level: the joints held_ holds
  VectorX piece_H_diagonal_, piece_g_;  // SolveEliminated's: the piece's H diagonal and g
  std::vector<int> skip_eliminated_;    // per level: steps left to go to the dual method directly
  std::vector<int> skip_backoff_;       // per level: the skip after its next failure, / 2
  bool slack_level_one_last_ = false;   // the last step's level 1 had s != 0
  std::vector<double> level_damping_;   // K_d per level
  // The level that holds every objective task and nothing else, where
  // phase 2's secant model is added (IkSolver::objective_curvature()); -1:
  // none (no objectives, or they share a level with other tasks).
  int curvature_level_ = -1;
  int solved_levels_ = 0;  // levels solved in the last DoStep
  LevelCounts level_counts_;
  MatrixX task_A_;  // rows of the task being loaded, up to max rows x n
  VectorX task_b_;
  // SolveEliminated in the row space: the rows W (row_count_ x n, the first
  // row_tasks_ the level's own), their right-hand side, G and its factor,
  // G's diagonal before the factorisation, the solution v; per joint D^-1,
  // x and the held joints' values.
  MatrixX row_W_, row_WT_, row_G_;  // row_WT_: W^T, n x row_count_
  VectorX row_rhs_, row_v_, row_G_diagonal_;
  VectorX row_dinv_, row_scaled_, row_x_, row_hold_;  // row_scaled_: D^-1 times a row
  int row_tasks_ = 0, row_count_ = 0;
  bool row_space_enabled_ = true;
  MatrixX M_;  // n x n normal matrix of the level
  VectorX h_;  // n
};

}  // namespace rcmik
