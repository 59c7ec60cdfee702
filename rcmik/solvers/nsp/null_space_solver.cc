#include "rcmik/solvers/nsp/null_space_solver.h"

#include <cmath>
#include <limits>

#include "rcmik/solvers/qp/dense_cholesky.h"

namespace rcmik {
namespace {
// Velocity bound violations below this (rad/s, m/s) are tolerated.
constexpr double kBoundTolerance = 1e-12;
// Regularisation of the null-space projectors: tiny against the squared
// singular values of the task Jacobians (rad, m), only guarding the inverse.
constexpr double kProjectorRegularisation = 1e-12;
// Relative to the largest diagonal entry of a level's gram matrix: the
// regularisation of a second factorisation where the first meets a
// non-positive pivot (Level::Pinv); 1e4 times the rounding of the gram.
constexpr double kRelativeRegularisation = 1e-12;
}  // namespace

void NullSpaceSolver::Level::Resize(int k, int n) {
  JP.setZero(k, n);
  JPpinvT.setZero(k, n);
  gram.setZero(k, k);
  factor.setZero(k, k);
  residual.setZero(k);
}

std::string NullSpaceSolver::CheckStack(const Stack& stack) const {
  // joint_limits is taken: the saturation keeps those limits at every level
  // anyway (it had been refused with a message saying so).
  auto refused = [](const StackTask& t) {
    return t.task->kind() == TaskKind::kInequality && t.task->type() != "joint_limits";
  };
  auto refuse = [](const std::string& where, const StackTask& t) {
    return where + " '" + std::string(t.task->type()) +
           "' is an inequality: null-space projection takes none but joint_limits (which its "
           "saturation keeps); use hqp, hqp3 or wqp";
  };
  for (std::size_t j = 0; j < stack.constraints.size(); ++j) {
    if (refused(stack.constraints[j])) {
      return refuse("constraints[" + std::to_string(j) + "]", stack.constraints[j]);
    }
  }
  for (std::size_t k = 0; k < stack.levels.size(); ++k) {
    for (std::size_t i = 0; i < stack.levels[k].size(); ++i) {
      if (refused(stack.levels[k][i])) {
        return refuse("tasks[" + std::to_string(k) + "][" + std::to_string(i) + "]",
                      stack.levels[k][i]);
      }
    }
  }
  return {};
}

void NullSpaceSolver::DoSetup() {
  const IkProblem& p = problem();
  const int n = p.num_joints();
  const Stack& stack = p.stack();
  levels_.assign(stack.num_levels(), std::vector<Level>());
  level_rows_.assign(stack.num_levels(), 0);
  level_A_.assign(stack.num_levels(), MatrixX());
  level_b_.assign(stack.num_levels(), VectorX());
  level_damping_.assign(stack.num_levels(), p.pose_damping());
  for (int k = 0; k < stack.num_levels(); ++k) {
    int rows = 0, extra = 0;
    bool rcm_only = true;
    for (const StackTask& t : stack.levels[k]) {
      if (t.task->kind() == TaskKind::kEquality) {
        rows += t.task->rows();
        extra += t.task->max_extra_rows();
      }
      rcm_only &= t.task->type() == "rcm";
    }
    // A workspace for every row count a step may load (full-size matrices:
    // blocks of larger ones cost several times the arithmetic at these sizes).
    level_rows_[k] = rows;
    levels_[k].assign(static_cast<std::size_t>(extra + 1), Level());
    for (int e = 0; e <= extra; ++e) levels_[k][static_cast<std::size_t>(e)].Resize(rows + e, n);
    level_A_[k].setZero(rows + extra, n);
    level_b_[k].setZero(rows + extra);
    if (rcm_only) level_damping_[k] = settings().gains.K_d1;
  }
  P_.setZero(n, n);
  x_.setZero(n);
  x_top_.setZero(n);
  x_blocking_.setZero(n);
  x_levels_.assign(stack.num_levels(), VectorX::Zero(n));
  soft_levels_ = first_soft_level() > 0 && first_soft_level() < stack.num_levels();
  a_.setZero(n);
  bound_.setZero(n);
  Pg_.setZero(n);
  saturated_.setConstant(n, false);
}

void NullSpaceSolver::Level::Pinv(double regularisation) {
  const int k = static_cast<int>(JP.rows());
  const auto factorise = [&](double added) {
    factor = gram;
    factor.diagonal().array() += added;
    return CholeskyInPlace(factor, k, 0.0);
  };
  // Rows that are nearly dependent at a large scale (an axis task's rows
  // near the opposite axis reach 1e4) leave pivots that rounding can make
  // negative under the absolute regularisation: a second try adds a floor
  // relative to the gram's scale.
  if (!factorise(regularisation) &&
      !factorise(regularisation + kRelativeRegularisation * gram.diagonal().maxCoeff())) {
    JPpinvT.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  JPpinvT = JP;
  for (Eigen::Index j = 0; j < JPpinvT.cols(); ++j) {
    double* column = JPpinvT.col(j).data();
    ForwardSubstitute(factor, k, column);
    BackSubstitute(factor, k, column);
  }
}

void NullSpaceSolver::PrioritisedStep(const Eigen::Ref<const MatrixX>& J,
                                      const Eigen::Ref<const VectorX>& b, double damping,
                                      Level& level) {
  level.JP.noalias() = J * P_;
  level.gram.noalias() = level.JP * level.JP.transpose();
  level.Pinv(damping);
  level.residual = b;
  level.residual.noalias() -= J * x_;
  x_.noalias() += level.JPpinvT.transpose() * level.residual;
  // The projector from the damped inverse would let lower levels leak a
  // share K_d / (sigma^2 + K_d) into this task; build it nearly undamped.
  level.Pinv(kProjectorRegularisation);
  P_.noalias() -= level.JPpinvT.transpose() * level.JP;
}

int NullSpaceSolver::LoadLevel(int k) {
  const IkEvaluation& p = evaluation();
  const Stack& stack = p.stack();
  int r = 0;
  for (int i = 0; i < static_cast<int>(stack.levels[k].size()); ++i) {
    const StackTask& t = stack.levels[k][i];
    if (t.task->kind() != TaskKind::kEquality) continue;
    const IkEvaluation::TaskRows& rows = p.level_rows(k, i);
    const double w = std::sqrt(t.weight);
    const int m = t.task->rows();
    level_A_[k].middleRows(r, m) = w * rows.jacobian;
    level_b_[k].segment(r, m) = (-w * t.gain) * rows.value;
    r += m;
    // Task::EvaluateExtra's rows, those it added at this q.
    const int e = rows.extra_rows;
    if (e == 0) continue;
    level_A_[k].middleRows(r, e) = w * rows.extra_jacobian.topRows(e);
    level_b_[k].segment(r, e) = (-w * t.gain) * rows.extra_value.head(e);
    r += e;
  }
  return r;
}

void NullSpaceSolver::Cascade(int end, bool record_levels) {
  const IkEvaluation& p = evaluation();
  const int n = p.num_joints();
  const int last_blocking = first_soft_level() - 1;
  P_.setZero();
  for (int i = 0; i < n; ++i) {
    x_[i] = saturated_[i] ? bound_[i] : 0.0;
    P_(i, i) = saturated_[i] ? 0.0 : 1.0;
  }
  for (int k = 0; k < end; ++k) {
    AddLevel(k);
    // The top level's own step: that of the first round, before any joint
    // was saturated for the levels below.
    if (k == 0 && saturated_.count() == 0) x_top_ = x_;
    if (record_levels && k > 0 && k < last_blocking) x_levels_[k] = x_;
  }
}

int NullSpaceSolver::WorstViolation(const VectorX& x) const {
  const VectorX& lo = evaluation().velocity_lower();
  const VectorX& hi = evaluation().velocity_upper();
  int worst = -1;
  double worst_violation = kBoundTolerance;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (saturated_[i]) continue;
    const double violation = std::max(lo[i] - x[i], x[i] - hi[i]);
    if (violation > worst_violation) {
      worst_violation = violation;
      worst = static_cast<int>(i);
    }
  }
  return worst;
}

bool NullSpaceSolver::SaturatingCascade(int end, bool with_objectives, bool record_levels) {
  const IkEvaluation& p = evaluation();
  const int n = p.num_joints();
  saturated_.setConstant(false);
  for (int round = 0; round <= n; ++round) {
    Cascade(end, record_levels && round == 0);
    if (with_objectives) ProjectObjectives();
    if (!x_.allFinite()) return false;
    // Saturate the free joint that leaves its bounds the most.
    const int worst = WorstViolation(x_);
    if (worst < 0) break;
    saturated_[worst] = true;
    bound_[worst] = std::clamp(x_[worst], p.velocity_lower()[worst], p.velocity_upper()[worst]);
  }
  return true;
}

void NullSpaceSolver::AddLevel(int k) {
  // The level's equality tasks, stacked and weighted by sqrt(K_t), in the
  // null space of the levels above: J = -dc/dq rows, b = -K_r c.
  if (level_A_[k].rows() == 0) return;
  const int rows = LoadLevel(k);
  PrioritisedStep(level_A_[k].topRows(rows), level_b_[k].head(rows), level_damping_[k],
                  levels_[k][static_cast<std::size_t>(rows - level_rows_[k])]);
}

void NullSpaceSolver::AddSoftLevels() {
  const IkEvaluation& p = evaluation();
  const Stack& stack = p.stack();
  x_blocking_ = x_;
  for (int k = first_soft_level(); k < stack.num_levels(); ++k) AddLevel(k);
  ProjectObjectives();
  // The largest share s in [0, 1] of the soft step within the bounds.
  const VectorX& lo = p.velocity_lower();
  const VectorX& hi = p.velocity_upper();
  double share = 1.0;
  for (Eigen::Index i = 0; i < x_.size(); ++i) {
    const double d = x_[i] - x_blocking_[i];
    if (d > 0.0 && x_blocking_[i] + d > hi[i]) {
      share = std::min(share, std::max(0.0, (hi[i] - x_blocking_[i]) / d));
    } else if (d < 0.0 && x_blocking_[i] + d < lo[i]) {
      share = std::min(share, std::max(0.0, (lo[i] - x_blocking_[i]) / d));
    }
  }
  if (share < 1.0) x_ = x_blocking_ + share * (x_ - x_blocking_);
}

void NullSpaceSolver::ProjectObjectives() {
  const IkEvaluation& p = evaluation();
  const Stack& stack = p.stack();
  if (!optimising()) return;
  // Gradient projection of every objective with the least-squares gain of
  // its row (eq. 13 on log m) inside what remains free.
  for (int k = 0; k < stack.num_levels(); ++k) {
    for (int i = 0; i < static_cast<int>(stack.levels[k].size()); ++i) {
      const StackTask& t = stack.levels[k][i];
      if (t.task->kind() != TaskKind::kObjective) continue;
      a_ = settings().dt * p.level_rows(k, i).jacobian.row(0).transpose();
      Pg_.noalias() = P_ * a_;
      // Damped like the pose level, as in hqp where the row shares that level.
      const double denominator = a_.dot(Pg_) + p.pose_damping() / t.weight;
      const double step = (objective_scale() * t.gain - a_.dot(x_)) / denominator;
      x_.noalias() += step * Pg_;
    }
  }
}

StepStatus NullSpaceSolver::DoStep(Eigen::Ref<VectorX> qdot) {
  const IkEvaluation& p = evaluation();
  // With soft levels, the joints are saturated for the blocking levels
  // only; the soft ones are added after (AddSoftLevels). The first round
  // records levels 0..k's prefix for each level k between the top and the
  // last blocking one.
  const int end = soft_levels_ ? first_soft_level() : p.stack().num_levels();
  if (!SaturatingCascade(end, /*with_objectives=*/!soft_levels_, /*record_levels=*/true)) {
    return StepStatus::kNumericalError;
  }
  if (soft_levels_) AddSoftLevels();
  // Bounds can exclude zero only if q started outside the limits; clamp once more.
  qdot = x_.cwiseMax(p.velocity_lower()).cwiseMin(p.velocity_upper());
  // Between the top and the last blocking level, each level's own step,
  // levels 0..k with the joints saturated for them alone (LevelStep): the
  // step above saturates joints for every level, and a joint a conflicting
  // lower level drives to its bound took the levels above it with it. A
  // prefix within the bounds is that step (the first round of its own
  // cascade, which would saturate nothing); the others are solved again.
  saturated_.setConstant(false);
  // The top level's own step likewise, saturated for it alone where its
  // first round leaves the bounds (clamped instead, it stalled a pose above
  // the RCM that nsp reaches with the pose alone; a helper's sweep).
  if (first_soft_level() > 1 && WorstViolation(x_top_) >= 0) {
    if (!SaturatingCascade(1, /*with_objectives=*/false)) return StepStatus::kNumericalError;
    x_top_ = x_;
    saturated_.setConstant(false);
  }
  for (int k = 1; k + 1 < first_soft_level(); ++k) {
    if (x_levels_[k].allFinite() && WorstViolation(x_levels_[k]) < 0) continue;
    if (!SaturatingCascade(k + 1, /*with_objectives=*/false)) return StepStatus::kNumericalError;
    x_levels_[k] = x_;
    saturated_.setConstant(false);
  }
  return StepStatus::kOk;
}

bool NullSpaceSolver::LevelStep(int k, Eigen::Ref<VectorX> qdot_levels) const {
  const int last_blocking = first_soft_level() - 1;
  if (k < 0 || k >= problem().stack().num_levels() - 1 || k > last_blocking) return false;
  // The top's and the levels' between it and the last blocking one (their
  // own saturations), or the blocking levels' of the step (soft levels).
  const VectorX& x = k == 0 ? x_top_ : k < last_blocking ? x_levels_[k] : x_blocking_;
  qdot_levels = x.cwiseMax(evaluation().velocity_lower()).cwiseMin(evaluation().velocity_upper());
  return true;
}

}  // namespace rcmik
