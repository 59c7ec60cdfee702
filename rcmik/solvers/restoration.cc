#include "rcmik/solvers/restoration.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rcmik/tasks/rcm_task.h"

namespace rcmik {
namespace {

// How a stack task enters the restoration's residual (restoration.h).
enum class RowUse { kNone, kRcm, kEquality, kHinge };

RowUse Use(const StackTask& t, bool with_inequalities) {
  switch (t.task->kind()) {
    case TaskKind::kEquality:
      if (!t.blocks_convergence()) return RowUse::kNone;  // soft (posture)
      return t.task->type() == "rcm" ? RowUse::kRcm : RowUse::kEquality;
    case TaskKind::kInequality:
      // The joint limits are held by the bounded step / the velocity bounds.
      return with_inequalities && t.task->type() != "joint_limits" ? RowUse::kHinge : RowUse::kNone;
    case TaskKind::kObjective:
      break;
  }
  return RowUse::kNone;
}

int Rows(const StackTask& t, RowUse use) {
  switch (use) {
    case RowUse::kNone:
      return 0;
    case RowUse::kRcm:
      return 3;
    case RowUse::kEquality:
    case RowUse::kHinge:
      break;
  }
  return t.task->rows();
}

// f(task, its rows, use) for every task that has rows: the levels, then the
// constraints. The Restoration takes the levels from the lowest up (on the
// paper's stack the pose, then the RCM: the order of its rows before the
// stack, which keeps its results to the bit; the order is immaterial to a
// least-squares problem otherwise), LinearisedStep from the highest down (the
// RCM, then the pose, as before).
template <typename F>
void ForEachRow(const IkEvaluation& p, bool with_inequalities, bool lowest_first, const F& f) {
  const Stack& stack = p.stack();
  for (int l = 0; l < stack.num_levels(); ++l) {
    const int k = lowest_first ? stack.num_levels() - 1 - l : l;
    for (std::size_t i = 0; i < stack.levels[k].size(); ++i) {
      const StackTask& t = stack.levels[k][i];
      const RowUse use = Use(t, with_inequalities);
      if (use != RowUse::kNone) f(t, p.level_rows(k, static_cast<int>(i)), use);
    }
  }
  for (std::size_t j = 0; j < stack.constraints.size(); ++j) {
    const StackTask& t = stack.constraints[j];
    const RowUse use = Use(t, with_inequalities);
    if (use != RowUse::kNone) f(t, p.constraint_rows(static_cast<int>(j)), use);
  }
}

int CountRows(const IkEvaluation& p, bool lowest_first) {
  int rows = 0;
  ForEachRow(
      p, /*with_inequalities=*/true, lowest_first,
      [&](const StackTask& t, const IkEvaluation::TaskRows&, RowUse use) { rows += Rows(t, use); });
  return rows;
}

// The row walk of Restoration::Residual and LinearisedStep::Compute: every
// task's c(q) into value.segment(row, k) and dc/dq into
// jacobian->middleRows(row, k) (if jacobian is not null), the RCM as its
// 3-row residual p_trocar - p_rcm with dc/dq = -J_rcm; then
// f(task, use, row, k). False if some task is undefined at q (its rows are
// left as they were).
template <typename F>
bool WriteRows(const IkEvaluation& p, bool lowest_first, VectorX& value, MatrixX* jacobian,
               const F& f) {
  bool valid = true;
  int row = 0;
  ForEachRow(p, /*with_inequalities=*/true, lowest_first,
             [&](const StackTask& t, const IkEvaluation::TaskRows& rows, RowUse use) {
               const int k = Rows(t, use);
               if (!rows.valid) {
                 valid = false;
               } else if (use == RowUse::kRcm) {
                 const RcmState& state = RcmTask::State(*rows.workspace);
                 value.segment<3>(row) = state.residual_B;
                 if (jacobian) jacobian->middleRows<3>(row) = -state.J_rcm;
                 f(t, use, row, k);
               } else {
                 value.segment(row, k) = rows.value;
                 if (jacobian) jacobian->middleRows(row, k) = rows.jacobian;
                 f(t, use, row, k);
               }
               row += k;
             });
  return valid;
}

}  // namespace

const char* Restoration::FallbackMessage(SolveStatus backend) {
  switch (backend) {
    case SolveStatus::kMaxIterations:
      return "restored point: the backend's solve from it ended at its iteration budget";
    case SolveStatus::kTimeBudget:
      return "restored point: the backend's solve from it ended at its time budget";
    case SolveStatus::kInfeasible:
      return "restored point: the backend's solve from it ended infeasible";
    case SolveStatus::kNumericalError:
      return "restored point: the backend's solve from it failed numerically";
    case SolveStatus::kStalled:
      return "restored point: the backend's solve from it stalled";
    case SolveStatus::kConverged:
    case SolveStatus::kFallback:
      break;
  }
  return "restored point: the backend's solve from it did not converge";
}

void Restoration::Setup(IkEvaluation& problem) {
  problem_ = &problem;
  const int rows = CountRows(problem, /*lowest_first=*/true);
  const int n = problem.num_joints();
  J_.setZero(rows, n);
  H_.setZero(n, n);
  JtJ_.setZero(n, n);
  r_.setZero(rows);
  g_.setZero(n);
  g_held_.setZero(n);
  held_.setConstant(n, false);
  dq_.setZero(n);
  first_q_.setZero(n);
  restored_q_.setZero(n);
  q_try_.setZero(n);
  ldlt_.compute(MatrixX::Identity(n, n));
}

double Restoration::Violation() const {
  const IkEvaluation& p = *problem_;
  double violation = 0.0;
  ForEachRow(p, /*with_inequalities=*/true, /*lowest_first=*/true,
             [&](const StackTask&, const IkEvaluation::TaskRows& rows, RowUse use) {
               if (!rows.valid) {
                 violation = std::numeric_limits<double>::infinity();
                 return;
               }
               switch (use) {
                 case RowUse::kRcm:
                   violation = std::max(
                       violation,
                       RcmTask::State(*rows.workspace).residual_B.lpNorm<Eigen::Infinity>());
                   break;
                 case RowUse::kEquality:
                   violation = std::max(violation, rows.value.lpNorm<Eigen::Infinity>());
                   break;
                 case RowUse::kHinge:
                   violation = std::max(violation, -rows.value.minCoeff());
                   break;
                 case RowUse::kNone:
                   break;
               }
             });
  return violation;
}

bool Restoration::Residual(const Pose& X_BEd, const VectorX& q, bool with_jacobian) {
  IkEvaluation& p = *problem_;
  p.Evaluate(q, X_BEd, with_jacobian);
  if (p.has_rcm() && !p.rcm_valid()) return false;
  const bool valid =
      WriteRows(p, /*lowest_first=*/true, r_, with_jacobian ? &J_ : nullptr,
                [&](const StackTask&, RowUse use, int row, int k) {
                  if (use != RowUse::kHinge) return;
                  for (int i = row; i < row + k; ++i) {  // min(c, 0): only a violated row pulls
                    if (!(r_[i] >= 0.0)) continue;       // violated (or NaN: refused below)
                    r_[i] = 0.0;
                    if (with_jacobian) J_.row(i).setZero();
                  }
                });
  if (!valid) return false;
  cost_ = 0.5 * r_.squaredNorm();
  converged_ = p.Converged();
  return std::isfinite(cost_) && (!with_jacobian || J_.allFinite());
}

bool Restoration::Begin(const Pose& X_BEd, const VectorX& q) {
  lambda_ = 1e-3;
  return Residual(X_BEd, q, /*with_jacobian=*/true);
}

void Restoration::BoundedStep(const VectorX& q) {
  const VectorX& lower = problem_->model().lower_limits();
  const VectorX& upper = problem_->model().upper_limits();
  held_.setConstant(false);
  for (int pass = 0; pass <= held_.size(); ++pass) {
    H_ = JtJ_;
    H_.diagonal().array() += lambda_;
    g_held_ = g_;
    for (Eigen::Index i = 0; i < held_.size(); ++i) {
      if (!held_[i]) continue;
      H_.row(i).setZero();
      H_.col(i).setZero();
      H_(i, i) = 1.0;
      g_held_[i] = 0.0;
    }
    ldlt_.compute(H_);
    dq_ = -ldlt_.solve(g_held_);
    bool changed = false;
    for (Eigen::Index i = 0; i < held_.size(); ++i) {
      if (!held_[i] && ((q[i] <= lower[i] && dq_[i] < 0.0) || (q[i] >= upper[i] && dq_[i] > 0.0))) {
        held_[i] = true;
        changed = true;
      }
    }
    if (!changed) return;
  }
}

bool Restoration::Iterate(const Pose& X_BEd, VectorX& q) {
  const IkEvaluation& p = *problem_;
  const double cost = cost_;
  g_.noalias() = J_.transpose() * r_;
  JtJ_.noalias() = J_.transpose() * J_;
  for (int attempt = 0; attempt < 30; ++attempt) {
    BoundedStep(q);
    q_try_ = (q + dq_).cwiseMax(p.model().lower_limits()).cwiseMin(p.model().upper_limits());
    if (dq_.allFinite() && Residual(X_BEd, q_try_, /*with_jacobian=*/false) && cost_ < cost) {
      q = q_try_;
      lambda_ = std::max(lambda_ / 3.0, 1e-12);
      return Residual(X_BEd, q, /*with_jacobian=*/true);
    }
    lambda_ *= 4.0;
    if (lambda_ > 1e12) break;
  }
  // No decrease: restore the state at q and report the stall.
  Residual(X_BEd, q, /*with_jacobian=*/true);
  return false;
}

void LinearisedStep::Setup(const IkEvaluation& problem) {
  const int rows = CountRows(problem, /*lowest_first=*/false);
  const int n = problem.num_joints();
  A_.setZero(rows, n);
  G_.setZero(rows, n);
  gram_.setZero(rows, rows);
  b_.setZero(rows);
  h_.setZero(rows);
  y_.setZero(rows);
  inequality_.setConstant(rows, false);
  active_.setConstant(rows, false);
  llt_.compute(MatrixX::Identity(rows, rows));
  H_.setZero(n, n);
  H_llt_.compute(MatrixX::Identity(n, n));
  HinvGt_.setZero(n, rows);
  schur_.setZero(rows, rows);
  schur_llt_.compute(MatrixX::Identity(rows, rows));
  mu_.setZero(rows);
  qdot_free_.setZero(n);
}

bool LinearisedStep::Solve(const IkEvaluation& problem, Eigen::Ref<VectorX> qdot) {
  gram_.noalias() = A_ * A_.transpose();
  gram_.diagonal().array() += problem.settings().gains.K_d1;
  llt_.compute(gram_);
  if (llt_.info() != Eigen::Success) return false;
  y_ = llt_.solve(b_);
  qdot.noalias() = A_.transpose() * y_;
  return qdot.allFinite();
}

bool LinearisedStep::HoldDampers(const IkEvaluation& problem, Eigen::Ref<VectorX> qdot) {
  // The same least squares in its primal form, H qdot = A^T b with
  // H = A^T A + K_d1 I (the inequality rows are zero rows of A), plus the
  // active dampers G_a qdot = h_a by their multipliers mu:
  //   qdot = qdot_free + H^-1 G_a^T mu,  (G_a H^-1 G_a^T) mu = h_a - G_a qdot_free.
  // A damper the step violates joins the active set, until the step keeps
  // every damper (at most one pass per row); inactive rows of the Schur
  // system are the identity with mu = 0.
  H_.noalias() = A_.transpose() * A_;
  H_.diagonal().array() += problem.settings().gains.K_d1;
  H_llt_.compute(H_);
  if (H_llt_.info() != Eigen::Success) return false;
  qdot_free_ = qdot;
  active_.setConstant(false);
  for (Eigen::Index pass = 0; pass < A_.rows(); ++pass) {
    bool added = false;
    for (Eigen::Index i = 0; i < A_.rows(); ++i) {
      if (!inequality_[i] || active_[i] || G_.row(i).dot(qdot) >= h_[i]) continue;
      active_[i] = true;
      added = true;
    }
    if (!added) return true;
    for (Eigen::Index i = 0; i < A_.rows(); ++i) {
      if (active_[i]) {
        HinvGt_.col(i) = G_.row(i).transpose();
      } else {
        HinvGt_.col(i).setZero();
      }
    }
    H_llt_.solveInPlace(HinvGt_);
    schur_.noalias() = G_ * HinvGt_;
    for (Eigen::Index i = 0; i < A_.rows(); ++i) {
      mu_[i] = active_[i] ? h_[i] - G_.row(i).dot(qdot_free_) : 0.0;
      if (active_[i]) continue;
      schur_.row(i).setZero();
      schur_.col(i).setZero();
      schur_(i, i) = 1.0;
    }
    schur_llt_.compute(schur_);
    if (schur_llt_.info() != Eigen::Success) return false;
    schur_llt_.solveInPlace(mu_);
    qdot = qdot_free_;
    qdot.noalias() += HinvGt_ * mu_;
    if (!qdot.allFinite()) return false;
  }
  return true;
}

StepStatus LinearisedStep::Compute(const IkEvaluation& problem, Eigen::Ref<VectorX> qdot) {
  if (problem.has_rcm() && !problem.rcm_valid()) return StepStatus::kNumericalError;
  bool any_inequality = false;
  const bool valid = WriteRows(problem, /*lowest_first=*/false, b_, &A_,
                               [&](const StackTask& t, RowUse use, int row, int k) {
                                 const bool inequality = use == RowUse::kHinge;
                                 inequality_.segment(row, k).setConstant(inequality);
                                 if (inequality) {  // G qdot >= h, held below
                                   any_inequality = true;
                                   G_.middleRows(row, k) = A_.middleRows(row, k);
                                   h_.segment(row, k) = -t.gain * b_.segment(row, k);
                                   A_.middleRows(row, k).setZero();
                                   b_.segment(row, k).setZero();
                                 } else {  // A qdot = -gain c
                                   b_.segment(row, k) *= -t.gain;
                                 }
                               });
  if (!valid) return StepStatus::kNumericalError;
  if (A_.rows() == 0) {
    qdot.setZero();
    return StepStatus::kOk;
  }
  if (!Solve(problem, qdot)) return StepStatus::kNumericalError;
  if (any_inequality && !HoldDampers(problem, qdot)) return StepStatus::kNumericalError;
  qdot = qdot.cwiseMax(problem.velocity_lower()).cwiseMin(problem.velocity_upper());
  return StepStatus::kOk;
}

}  // namespace rcmik
