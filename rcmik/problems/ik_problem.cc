#include "rcmik/problems/ik_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rcmik/kinematics/se3.h"

namespace rcmik {
namespace {
// m below which the log-m row is taken at this m (a singular chain).
constexpr double kMinManipulability = 1e-9;
}  // namespace

namespace {
Stack DefaultStack(const Model& model, const std::optional<RcmGeometry>& rcm,
                   const SolverSettings& settings) {
  if (!rcm) return PaperStack(model, "", "", settings);
  return PaperStack(model, model.frames()[rcm->pre_frame].link,
                    model.frames()[rcm->post_frame].link, settings);
}
}  // namespace

IkProblem::IkProblem(const Model& model, const std::optional<RcmGeometry>& rcm,
                     const SolverSettings& settings)
    : IkProblem(model, rcm, settings, DefaultStack(model, rcm, settings)) {}

IkProblem::IkProblem(const Model& model, const std::optional<RcmGeometry>& rcm,
                     const SolverSettings& settings, Stack stack)
    : model_(model), rcm_(rcm), stack_(std::move(stack)), settings_(settings) {}

IkEvaluation::IkEvaluation(const IkProblem& problem)
    : problem_(problem),
      rcm_(problem.rcm()),
      data_(problem.model()),
      manipulability_workspace_(problem.num_joints()),
      rcm_state_(problem.model()),
      J_ee_(6, problem.num_joints()),
      pose_A_(6, problem.num_joints()),
      rcm_task_A_(2, problem.num_joints()),
      gradient_(problem.num_joints()),
      manipulability_A_(problem.num_joints()),
      qdot_lower_(problem.num_joints()),
      qdot_upper_(problem.num_joints()) {
  J_ee_.setZero();
  pose_A_.setZero();
  rcm_task_A_.setZero();
  gradient_.setZero();
  manipulability_A_.setZero();
  for (const auto& level : stack().levels) {
    std::vector<TaskRows> rows;
    for (const StackTask& t : level) rows.push_back(MakeRows(t));
    level_rows_.push_back(std::move(rows));
  }
  for (const StackTask& t : stack().constraints) constraint_rows_.push_back(MakeRows(t));
}

IkEvaluation::TaskRows IkEvaluation::MakeRows(const StackTask& t) const {
  TaskRows rows;
  rows.value.setZero(t.task->rows());
  rows.jacobian.setZero(t.task->rows(), num_joints());
  rows.workspace = t.task->MakeWorkspace(model());
  return rows;
}

void IkEvaluation::SetTrocar(const Vector3& p_trocar_B) {
  if (rcm_) rcm_->p_trocar_B = p_trocar_B;
}

void IkEvaluation::EvaluateStack(const Eigen::Ref<const VectorX>& q, const Pose& X_BEd) {
  const Vector3 trocar = rcm_ ? rcm_->p_trocar_B : Vector3::Zero();
  const TaskContext context{model(), data_, q, X_BEd, trocar};
  min_clearance_ = std::numeric_limits<double>::infinity();
  auto evaluate = [&](const StackTask& t, TaskRows& rows) {
    rows.valid = t.task->Evaluate(context, *rows.workspace, rows.value, rows.jacobian);
    rows.error = rows.valid ? t.task->Error(*rows.workspace, rows.value)
                            : std::numeric_limits<double>::infinity();
    if (t.task->type() == "distance" && rows.valid) {
      min_clearance_ = std::min(min_clearance_, rows.value.minCoeff());
    }
  };
  for (std::size_t k = 0; k < level_rows_.size(); ++k) {
    for (std::size_t i = 0; i < level_rows_[k].size(); ++i) {
      evaluate(stack().levels[k][i], level_rows_[k][i]);
    }
  }
  for (std::size_t j = 0; j < constraint_rows_.size(); ++j) {
    evaluate(stack().constraints[j], constraint_rows_[j]);
  }
}

double IkEvaluation::top_level_error_ratio() const {
  double ratio = 0.0;
  if (level_rows_.empty()) return ratio;
  for (std::size_t i = 0; i < level_rows_[0].size(); ++i) {
    const double tolerance = stack().levels[0][i].tolerance;
    if (std::isinf(tolerance)) continue;
    ratio = std::max(ratio, level_rows_[0][i].error / tolerance);
  }
  return ratio;
}

void IkEvaluation::Evaluate(const Eigen::Ref<const VectorX>& q, const Pose& X_BEd,
                            bool with_tasks) {
  const Model& model = problem_.model();
  const int tip = model.tip_frame();
  ForwardKinematics(model, data_, q);
  FrameJacobian(model, data_, tip, J_ee_);
  const Pose& X_BE = data_.X_BF[tip];
  e_ee_ = PoseError(X_BE, X_BEd);
  pose_error_ = e_ee_.norm();
  if (rcm_) rcm_valid_ = ComputeRcm(model, data_, *rcm_, rcm_state_);
  EvaluateStack(q, X_BEd);
  if (!with_tasks) {
    manipulability_ = Manipulability(J_ee_);
    return;
  }
  manipulability_ = ManipulabilityAndGradient(J_ee_, ManipulabilityKind::kFull,
                                              manipulability_workspace_, gradient_);
  // grad(log m); the floor only guards a singular configuration (m = 0).
  manipulability_A_ =
      (settings().dt / std::max(manipulability_, kMinManipulability)) * gradient_.transpose();
  PoseErrorJacobian(X_BE, X_BEd, J_ee_, pose_A_);
  if (rcm_ && rcm_valid_) {
    const Eigen::Matrix<double, 3, 2> U = ShaftNormalBasis(rcm_state_.shaft_direction_B);
    rcm_task_A_.noalias() = U.transpose() * rcm_state_.J_rcm;
    rcm_task_b_.noalias() = settings().gains.K_r1 * U.transpose() * rcm_state_.residual_B;
  }
  const double inv_dt = 1.0 / settings().dt;
  qdot_lower_ = ((model.lower_limits() - q) * inv_dt).cwiseMax(-model.velocity_limits());
  qdot_upper_ = ((model.upper_limits() - q) * inv_dt).cwiseMin(model.velocity_limits());
}

double IkEvaluation::error_ratio() const {
  double ratio = 0.0;
  auto add = [&](const StackTask& t, const TaskRows& rows) {
    if (!std::isinf(t.tolerance)) ratio = std::max(ratio, rows.error / t.tolerance);
  };
  for (std::size_t k = 0; k < level_rows_.size(); ++k) {
    for (std::size_t i = 0; i < level_rows_[k].size(); ++i)
      add(stack().levels[k][i], level_rows_[k][i]);
  }
  for (std::size_t j = 0; j < constraint_rows_.size(); ++j) {
    add(stack().constraints[j], constraint_rows_[j]);
  }
  return ratio;
}

bool IkEvaluation::Converged() const {
  if (has_rcm() && !rcm_valid_) return false;
  auto met = [](const StackTask& t, const TaskRows& rows) {
    return rows.valid && (std::isinf(t.tolerance) || rows.error < t.tolerance);
  };
  for (std::size_t k = 0; k < level_rows_.size(); ++k) {
    for (std::size_t i = 0; i < level_rows_[k].size(); ++i) {
      if (!met(stack().levels[k][i], level_rows_[k][i])) return false;
    }
  }
  for (std::size_t j = 0; j < constraint_rows_.size(); ++j) {
    if (!met(stack().constraints[j], constraint_rows_[j])) return false;
  }
  return true;
}

}  // namespace rcmik
