// `nsp`: classic task-priority null-space projection with damped
// pseudo-inverses, J^# = J^T (J J^T + K_d I)^-1 (the closed form of the
// damped least squares used by the QP solvers).
//
// Over a task stack (rcmik/problems/stack.h) of equality tasks and objectives:
//   qdot_1 = J_1^# b_1                                   (level 1, e.g. the RCM)
//   qdot_k = qdot_{k-1} + (J_k N_{k-1})^# (b_k - J_k qdot_{k-1})   (level k)
//   qdot   = qdot_K + s N_K a,  a = dt grad(log m)       (gradient projection)
// with J_k the level's equality rows stacked and weighted by sqrt(K_t)
// (each task's with the Task::EvaluateExtra rows it adds at q),
// b_k = -K_r c, N_k the projector onto the null space of [J_1; ...; J_k],
// built from nearly undamped inverses J^+: with the damped J^# a projected
// gradient leaks into the higher tasks and kept the RCM error above 1e-5 on
// kc2_helix_rcm (1/100 points converged). The gain s is the least-squares
// step of the manipulability row (eq. 13, on log m) inside N_K:
//   s = (K_r3 - a^T qdot_K) / (a^T N_K a + K_d / K_t3),
// K_d the damping of the pose's level (K_d1 without an RCM, else K_d2), the
// same step hqp takes with the row beside the pose; the term is left out
// unless optimising(). A level of RCM tasks is damped with K_d1. On the
// paper's stack this is the classic RCM > pose > gradient projection.
//
// Joint limits (eq. 17) are kept by saturation: a joint whose velocity would
// leave its bounds is fixed at the bound, its column removed from every task
// (its contribution moved into the right-hand sides), and the cascade solved
// again, at most n times (in the spirit of Flacco et al.'s SNS). The steps of
// the upper levels alone that the guard of IkSolver::Correct needs
// (LevelStep) saturate joints for those levels only.
#pragma once

#include <string>
#include <vector>

#include "rcmik/solvers/solver.h"

namespace rcmik {

class NullSpaceSolver final : public IkSolver {
 public:
  std::string_view name() const override { return "nsp"; }
  bool strict_priorities() const override { return true; }
  // Levels of equality tasks and objectives; no inequalities.
  std::string CheckStack(const Stack& stack) const override;

 protected:
  void DoSetup() override;
  StepStatus DoStep(Eigen::Ref<VectorX> qdot) override;
  // Levels 0..k's qdot of the last step: the top's of the first round,
  // before any joint was saturated for the levels below; a level's between
  // the top and the last blocking one with the joints saturated for levels
  // 0..k alone; the blocking levels' of the step when soft levels follow.
  bool LevelStep(int k, Eigen::Ref<VectorX> qdot_levels) const override;

 private:
  // Scratch space for one task of k rows.
  struct Level {
    void Resize(int k, int n);
    // JPpinvT = (gram + regularisation I)^-1 JP, the transposed damped
    // inverse, by the Cholesky factor of the regularised gram = JP JP^T
    // (the QP backend's small-matrix kernels, rcmik/solvers/qp/dense_cholesky.h:
    // at k x k = 2 x 2 .. 6 x 6 Eigen's dynamic-size factorisation and
    // triangular solves cost several times the arithmetic). NaN if that is
    // not positive definite even with a floor relative to its scale.
    void Pinv(double regularisation);
    MatrixX JP, JPpinvT, gram, factor;  // k x n, k x n, k x k, k x k
    VectorX residual;                   // k
  };
  // x += (J P)^# (b - J x) with the damped inverse, then P <- P - (J P)^+ (J P)
  // with a nearly undamped one, so that P is a true null-space projector.
  void PrioritisedStep(const Eigen::Ref<const MatrixX>& J, const Eigen::Ref<const VectorX>& b,
                       double damping, Level& level);
  // The cascade of levels [0, end) from scratch, the joints in saturated_
  // fixed at their bounds. With record_levels, x after each level k with
  // 0 < k < the last blocking one goes to x_levels_[k].
  void Cascade(int end, bool record_levels);
  // The cascade of levels [0, end), then (with_objectives, while optimising)
  // the objectives, again with the free joint that leaves its bounds the
  // most saturated, until none does (at most n times); false if not finite.
  // With record_levels, its first round (no joint saturated) records the
  // levels' prefixes (Cascade).
  bool SaturatingCascade(int end, bool with_objectives, bool record_levels = false);
  // The index of the free joint whose velocity x leaves its bounds the most
  // (by more than kBoundTolerance), or -1.
  int WorstViolation(const VectorX& x) const;
  // Level k's step in the null space of the levels above (PrioritisedStep).
  void AddLevel(int k);
  // The soft levels (IkSolver::first_soft_level()) and then the objectives
  // on top of the blocking levels' x_, as one share scaled back to the
  // velocity bounds: a soft task never saturates a joint, so it never
  // moves the joints the levels above it use.
  void AddSoftLevels();
  // The objectives' gradient projection in what P_ leaves free (optimising only).
  void ProjectObjectives();
  // Level k's equality rows and targets into the first rows of level_A_[k],
  // level_b_[k] (sized for every task's extra rows); returns their number.
  int LoadLevel(int k);

  // Per stack level, one per row count a step may load: levels_[k][e] for
  // level_rows_[k] + e rows (e: the Task::EvaluateExtra rows added).
  std::vector<std::vector<Level>> levels_;
  std::vector<int> level_rows_;
  std::vector<MatrixX> level_A_;       // the level's equality rows, sqrt(K_t) J
  std::vector<VectorX> level_b_;       // and targets, -sqrt(K_t) K_r c
  std::vector<double> level_damping_;  // K_d1 for an RCM level, else the pose's
  MatrixX P_;  // n x n: what remains free; saturated joints have zero rows and columns
  VectorX x_, x_top_, bound_, a_, Pg_;  // a_: the manipulability row A_3^T
  VectorX x_blocking_;                  // x_ after the blocking levels (soft levels only)
  std::vector<VectorX> x_levels_;       // levels 0..k's own step, 0 < k < the last blocking
  bool soft_levels_ = false;            // 0 < first_soft_level() < levels
  Eigen::Array<bool, Eigen::Dynamic, 1> saturated_;
};

}  // namespace rcmik
