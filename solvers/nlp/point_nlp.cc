#include "solvers/nlp/point_nlp.h"

#include <cmath>

namespace rcmik {

void PointNlp::Setup(IkProblem& problem, const NlpWeights& weights) {
  problem_ = &problem;
  weights_ = weights;
  manipulability_on_ = problem.settings().manipulability;
  n_ = problem.num_joints();
  m_ = problem.has_rcm() ? 8 : 6;
  seed_.setZero(n_);
  start_.setZero(n_);
  lower_ = problem.model().lower_limits();
  upper_ = problem.model().upper_limits();
  q_cached_.setZero(n_);
  grad_.setZero(n_);
  c_.setZero(m_);
  Jc_.setZero(m_, n_);
  cached_ = false;
  valid_ = false;
}

bool PointNlp::Reset(const Pose& X_BEd, const Eigen::Ref<const VectorX>& seed,
                     const Eigen::Ref<const VectorX>& start) {
  X_BEd_ = X_BEd;
  seed_ = seed;
  start_ = start;
  cached_ = false;
  U_.setZero();
  if (problem_->has_rcm()) {
    problem_->Evaluate(start_, X_BEd_);
    if (!problem_->rcm_valid()) return false;
    const RcmGeometry& rcm = *problem_->rcm();
    const Data& data = problem_->data();
    const Vector3 s =
        (data.X_BF[rcm.post_frame].translation() - data.X_BF[rcm.pre_frame].translation())
            .normalized();
    if (!s.allFinite()) return false;
    // u1: the base axis least aligned with s, made orthogonal to it.
    Eigen::Index axis = 0;
    s.cwiseAbs().minCoeff(&axis);
    Vector3 u1 = Vector3::Unit(axis) - s[axis] * s;
    u1.normalize();
    U_.col(0) = u1;
    U_.col(1) = s.cross(u1);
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
  IkProblem& p = *problem_;
  p.Evaluate(qv, X_BEd_);
  if (p.has_rcm() && !p.rcm_valid()) return false;

  c_.head<6>() = p.pose_error_vector();
  Jc_.topRows<6>() = -p.pose_A();
  if (p.has_rcm()) {
    c_.tail<2>().noalias() = U_.transpose() * p.rcm_state().residual_B;
    Jc_.bottomRows<2>().noalias() = -U_.transpose() * p.rcm_A();
  }
  if (manipulability_on_) {
    f_ = -weights_.w_m * p.manipulability() + 0.5 * weights_.w_reg * (qv - seed_).squaredNorm();
    grad_ = -weights_.w_m * p.manipulability_gradient();
    grad_.noalias() += weights_.w_reg * (qv - seed_);
  } else {
    f_ = 0.5 * (qv - seed_).squaredNorm();
    grad_ = qv - seed_;
  }
  valid_ = std::isfinite(f_) && grad_.allFinite() && c_.allFinite() && Jc_.allFinite();
  return valid_;
}

void Restoration::Setup(IkProblem& problem) {
  problem_ = &problem;
  const int rows = problem.has_rcm() ? 9 : 6;
  const int n = problem.num_joints();
  J_.setZero(rows, n);
  H_.setZero(n, n);
  r_.setZero(rows);
  g_.setZero(n);
  dq_.setZero(n);
  first_q_.setZero(n);
  restored_q_.setZero(n);
  q_try_.setZero(n);
  ldlt_.compute(MatrixX::Identity(n, n));
}

bool Restoration::Residual(const Pose& X_BEd, const VectorX& q, bool with_jacobian) {
  IkProblem& p = *problem_;
  p.Evaluate(q, X_BEd, with_jacobian);
  if (p.has_rcm() && !p.rcm_valid()) return false;
  r_.head<6>() = p.pose_error_vector();
  if (with_jacobian) J_.topRows<6>() = -p.pose_A();
  if (p.has_rcm()) {
    r_.tail<3>() = p.rcm_state().residual_B;
    if (with_jacobian) J_.bottomRows<3>() = -p.rcm_A();
  }
  cost_ = 0.5 * r_.squaredNorm();
  converged_ = p.Converged();
  return std::isfinite(cost_) && (!with_jacobian || J_.allFinite());
}

bool Restoration::Begin(const Pose& X_BEd, const VectorX& q) {
  lambda_ = 1e-3;
  return Residual(X_BEd, q, /*with_jacobian=*/true);
}

bool Restoration::Iterate(const Pose& X_BEd, VectorX& q) {
  const IkProblem& p = *problem_;
  const double cost = cost_;
  g_.noalias() = J_.transpose() * r_;
  H_.noalias() = J_.transpose() * J_;
  for (int attempt = 0; attempt < 30; ++attempt) {
    H_.diagonal() = (J_.transpose() * J_).diagonal().array() + lambda_;
    ldlt_.compute(H_);
    dq_ = -ldlt_.solve(g_);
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

void LinearisedStep::Setup(const IkProblem& problem) {
  const int rows = problem.has_rcm() ? 9 : 6;
  A_.setZero(rows, problem.num_joints());
  gram_.setZero(rows, rows);
  b_.setZero(rows);
  y_.setZero(rows);
  llt_.compute(MatrixX::Identity(rows, rows));
}

StepStatus LinearisedStep::Compute(const IkProblem& problem, Eigen::Ref<VectorX> qdot) {
  if (problem.has_rcm()) {
    if (!problem.rcm_valid()) return StepStatus::kNumericalError;
    A_.topRows<3>() = problem.rcm_A();
    b_.head<3>() = problem.rcm_b();
  }
  A_.bottomRows<6>() = problem.pose_A();
  b_.tail<6>() = problem.pose_b();
  gram_.noalias() = A_ * A_.transpose();
  gram_.diagonal().array() += problem.settings().gains.K_d1;
  llt_.compute(gram_);
  if (llt_.info() != Eigen::Success) return StepStatus::kNumericalError;
  y_ = llt_.solve(b_);
  qdot.noalias() = A_.transpose() * y_;
  if (!qdot.allFinite()) return StepStatus::kNumericalError;
  qdot = qdot.cwiseMax(problem.velocity_lower()).cwiseMin(problem.velocity_upper());
  return StepStatus::kOk;
}

}  // namespace rcmik
