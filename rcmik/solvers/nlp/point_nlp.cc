#include "rcmik/solvers/nlp/point_nlp.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "rcmik/tasks/manipulability_task.h"
#include "rcmik/tasks/pose_task.h"
#include "rcmik/tasks/rcm_task.h"

namespace rcmik {

void PointNlp::Setup(IkEvaluation& problem, const NlpWeights& weights, NlpForm form) {
  problem_ = &problem;
  weights_ = weights;
  n_ = problem.num_joints();
  equalities_.clear();
  inequalities_.clear();
  objectives_.clear();
  soft_.clear();
  relaxed_.clear();
  m_eq_ = m_in_ = 0;
  // The objectives' weights relative to the paper's manipulability weight.
  const double K_t3 =
      problem.settings().gains.K_t3 > 0.0 ? problem.settings().gains.K_t3 : TaskGains().K_t3;
  const Stack& stack = problem.stack();
  const auto hard = [](const StackTask& t) {
    return t.task->kind() == TaskKind::kEquality && t.blocks_convergence();
  };
  // kRelaxed: the highest level with a hard equality keeps it hard.
  int hard_level = stack.num_levels();
  for (int k = stack.num_levels() - 1; k >= 0; --k) {
    if (std::any_of(stack.levels[k].begin(), stack.levels[k].end(), hard)) hard_level = k;
  }
  const bool relaxed = form == NlpForm::kRelaxed;
  // The pose tasks among the constraint equalities: position is implied by
  // an axis or pose task (of the same tip and target), axis by a pose task;
  // the implied rows are left out, as repeated rows would make the
  // constraint Jacobian rank-deficient (LICQ) and count against the joints.
  const auto variant = [](const StackTask& t) -> std::optional<PoseVariant> {
    const auto* pose = dynamic_cast<const PoseTask*>(t.task.get());
    if (pose == nullptr) return std::nullopt;
    return pose->variant();
  };
  bool has_axis = false, has_pose = false;
  for (int k = 0; k < stack.num_levels(); ++k) {
    if (relaxed && k != hard_level) continue;
    for (const StackTask& t : stack.levels[k]) {
      if (!hard(t)) continue;
      has_axis |= variant(t) == PoseVariant::kAxis;
      has_pose |= variant(t) == PoseVariant::kFull;
    }
  }
  const auto implied = [&](const StackTask& t) {
    const std::optional<PoseVariant> v = variant(t);
    return (v == PoseVariant::kPosition && (has_axis || has_pose)) ||
           (v == PoseVariant::kAxis && has_pose);
  };
  auto add = [&](const StackTask& t, int level, int index) {
    Term term;
    term.level = level;
    term.index = index;
    term.rows = t.task->rows();
    term.tolerance = t.tolerance;
    switch (t.task->kind()) {
      case TaskKind::kEquality:
        if (!t.blocks_convergence()) {  // soft: (w / 2) |c|^2 in f
          term.weight = t.weight;
          soft_.push_back(std::move(term));
          return;
        }
        if (relaxed && level > hard_level) {  // (1/2) |c|^2 in f
          relaxed_.push_back(std::move(term));
          return;
        }
        if (implied(t)) return;
        term.rcm = t.task->type() == "rcm";
        term.row = m_eq_;
        m_eq_ += term.rows;
        equalities_.push_back(std::move(term));
        return;
      case TaskKind::kInequality:
        if (t.task->type() == "joint_limits") return;  // the variable bounds
        term.row = m_in_;
        m_in_ += term.rows;
        inequalities_.push_back(std::move(term));
        return;
      case TaskKind::kObjective:
        // No objective in the relaxed form, nor with the optimisation off
        // (solver.manipulability false), as in the differential solvers.
        if (relaxed || !problem.settings().manipulability) return;
        term.weight = weights_.w_m * (t.weight / K_t3);
        term.paper_manipulability = t.task->type() == "manipulability";
        objectives_.push_back(std::move(term));
        return;
    }
  };
  // The levels from the lowest up: the order of the rows is immaterial to
  // an NLP without priorities; this one is the order of the fixed NLP before
  // the stack (the pose rows, then the RCM's), which keeps the paper's stack
  // to the bit.
  for (int k = stack.num_levels() - 1; k >= 0; --k) {
    for (std::size_t i = 0; i < stack.levels[k].size(); ++i) {
      add(stack.levels[k][i], k, static_cast<int>(i));
    }
  }
  for (std::size_t j = 0; j < stack.constraints.size(); ++j) {
    add(stack.constraints[j], -1, static_cast<int>(j));
  }
  for (Term& t : inequalities_) t.row += m_eq_;  // after the equalities
  optimising_ = !objectives_.empty() || !soft_.empty() || !relaxed_.empty();
  seed_.setZero(n_);
  start_.setZero(n_);
  lower_ = problem.model().lower_limits();
  upper_ = problem.model().upper_limits();
  q_cached_.setZero(n_);
  grad_.setZero(n_);
  c_.setZero(num_constraints());
  Jc_.setZero(num_constraints(), n_);
  q_step_.setZero(n_);
  grad_plus_.setZero(n_);
  grad_minus_.setZero(n_);
  cached_ = false;
  valid_ = false;
}

const IkEvaluation::TaskRows& PointNlp::RowsOf(const Term& t) const {
  return t.level < 0 ? problem_->constraint_rows(t.index) : problem_->level_rows(t.level, t.index);
}

bool PointNlp::Reset(const Pose& X_BEd, const Eigen::Ref<const VectorX>& seed,
                     const Eigen::Ref<const VectorX>& start) {
  X_BEd_ = X_BEd;
  seed_ = seed;
  start_ = start;
  cached_ = false;
  bool evaluated = false;
  for (Term& t : equalities_) {
    if (!t.rcm) continue;
    if (!evaluated) {  // once, before the first RCM task
      problem_->Evaluate(start_, X_BEd_);
      evaluated = true;
    }
    const IkEvaluation::TaskRows& rows = RowsOf(t);
    if (!rows.valid) return false;
    // U at the start's shaft direction, fixed for the point.
    t.U = ShaftNormalBasis(RcmTask::State(*rows.workspace).shaft_direction_B);
  }
  return Evaluate(start_.data());
}

bool PointNlp::Evaluate(const double* q) {
  const Eigen::Map<const VectorX> qv(q, n_);
  if (cached_ && qv == q_cached_) return valid_;
  q_cached_ = qv;
  cached_ = true;
  valid_ = false;
  if (!qv.allFinite()) return false;
  IkEvaluation& p = *problem_;
  p.Evaluate(qv, X_BEd_);
  if (p.has_rcm() && !p.rcm_valid()) return false;

  for (Term& t : equalities_) {
    const IkEvaluation::TaskRows& rows = RowsOf(t);
    if (!rows.valid) return false;
    if (t.rcm) {  // the RCM's rows in the frozen basis
      const RcmState& state = RcmTask::State(*rows.workspace);
      c_.segment<2>(t.row).noalias() = t.U.transpose() * state.residual_B;
      Jc_.middleRows<2>(t.row).noalias() = -t.U.transpose() * state.J_rcm;
      continue;
    }
    c_.segment(t.row, t.rows) = rows.value;
    Jc_.middleRows(t.row, t.rows) = rows.jacobian;
  }
  for (const Term& t : inequalities_) {
    const IkEvaluation::TaskRows& rows = RowsOf(t);
    if (!rows.valid) return false;
    c_.segment(t.row, t.rows) = rows.value;
    Jc_.middleRows(t.row, t.rows) = rows.jacobian;
  }
  if (objectives_.size() == 1 && objectives_[0].paper_manipulability) {
    // The paper's stack: -w log m and its gradient (-w / m) grad m from the
    // problem's m and grad m (the task's values), in the expressions of the
    // NLP before the stack, so that the paper's results keep their digits.
    const Term& t = objectives_[0];
    if (!RowsOf(t).valid) return false;
    const double m = std::max(p.manipulability(), ManipulabilityTask::kMinManipulability);
    f_ = -t.weight * std::log(m) + 0.5 * weights_.w_reg * (qv - seed_).squaredNorm();
    grad_ = (-t.weight / m) * p.manipulability_gradient();
    grad_.noalias() += weights_.w_reg * (qv - seed_);
  } else if (!objectives_.empty()) {
    // -w_o c_o (c_o = log m: scale-free, point_nlp.h; m floored by the task).
    f_ = 0.5 * weights_.w_reg * (qv - seed_).squaredNorm();
    grad_ = weights_.w_reg * (qv - seed_);
    for (const Term& t : objectives_) {
      const IkEvaluation::TaskRows& rows = RowsOf(t);
      if (!rows.valid) return false;
      f_ -= t.weight * rows.value[0];
      grad_.noalias() -= t.weight * rows.jacobian.row(0).transpose();
    }
  } else if (!relaxed_.empty()) {
    f_ = 0.5 * weights_.w_relaxed * (qv - seed_).squaredNorm();
    grad_ = weights_.w_relaxed * (qv - seed_);
  } else {
    f_ = 0.5 * (qv - seed_).squaredNorm();
    grad_ = qv - seed_;
  }
  for (const Term& t : relaxed_) {
    const IkEvaluation::TaskRows& rows = RowsOf(t);
    if (!rows.valid) return false;
    f_ += 0.5 * rows.value.squaredNorm();
    grad_.noalias() += rows.jacobian.transpose() * rows.value;
  }
  for (const Term& t : soft_) {
    const IkEvaluation::TaskRows& rows = RowsOf(t);
    if (!rows.valid) return false;
    f_ += 0.5 * t.weight * rows.value.squaredNorm();
    grad_.noalias() += t.weight * rows.jacobian.transpose() * rows.value;
  }
  valid_ = std::isfinite(f_) && grad_.allFinite() && c_.allFinite() && Jc_.allFinite();
  return valid_;
}

bool PointNlp::Met(const std::vector<Term>& terms) const {
  if (!valid_) return false;
  return std::all_of(terms.begin(), terms.end(), [&](const Term& t) {
    const IkEvaluation::TaskRows& rows = RowsOf(t);
    return rows.valid && rows.error < t.tolerance;
  });
}

bool PointNlp::ConstraintsMet() const { return Met(equalities_) && Met(inequalities_); }

bool PointNlp::InequalitiesMet() const { return Met(inequalities_); }

double PointNlp::max_violation() const {
  double violation = m_eq_ > 0 ? c_.head(m_eq_).lpNorm<Eigen::Infinity>() : 0.0;
  if (m_in_ > 0) violation = std::max(violation, -c_.tail(m_in_).minCoeff());
  return violation;
}

bool PointNlp::LagrangianGradient(const double* q, double sigma, const double* lambda,
                                  VectorX& out) {
  if (!Evaluate(q)) return false;
  out = sigma * grad_;
  out.noalias() += Jc_.transpose() * Eigen::Map<const VectorX>(lambda, num_constraints());
  return true;
}

bool PointNlp::LagrangianHessian(const double* q, double sigma, const double* lambda, MatrixX& H) {
  if (!LagrangianGradient(q, sigma, lambda, grad_minus_)) return false;  // at q
  q_step_ = Eigen::Map<const VectorX>(q, n_);
  for (int j = 0; j < n_; ++j) {
    const double qj = q_step_[j];
    q_step_[j] = qj + kHessianStep;
    const bool ok = LagrangianGradient(q_step_.data(), sigma, lambda, grad_plus_);
    q_step_[j] = qj;
    if (!ok) return false;
    H.col(j) = (grad_plus_ - grad_minus_) / kHessianStep;
  }
  for (int j = 0; j < n_; ++j) {
    for (int i = j + 1; i < n_; ++i) H(i, j) = H(j, i) = 0.5 * (H(i, j) + H(j, i));
  }
  return Evaluate(q) && H.allFinite();
}

}  // namespace rcmik
