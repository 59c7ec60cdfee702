#include "rcmik/problems/ik_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rcmik/kinematics/se3.h"
#include "rcmik/tasks/manipulability_task.h"
#include "rcmik/tasks/pose_task.h"
#include "rcmik/tasks/rcm_task.h"

namespace rcmik {
namespace {
// Frames whose Jacobians one configuration keeps: the tip (pose and
// manipulability) and the one or two frames of a distance task.
constexpr int kJacobianCacheFrames = 4;

Stack DefaultStack(const Model& model, const std::optional<RcmGeometry>& rcm,
                   const SolverSettings& settings) {
  if (!rcm) return PaperStack(model, "", "", settings);
  return PaperStack(model, model.frames()[rcm->pre_frame].link,
                    model.frames()[rcm->post_frame].link, settings);
}
}  // namespace

IkProblem::IkProblem(const Model& model, const std::optional<RcmGeometry>& rcm,
                     const SolverSettings& settings, const std::optional<Stack>& stack)
    : IkProblem(model, rcm, settings, stack ? *stack : DefaultStack(model, rcm, settings)) {}

IkProblem::IkProblem(const Model& model, const std::optional<RcmGeometry>& rcm,
                     const SolverSettings& settings, Stack stack)
    : model_(model), rcm_(rcm), stack_(std::move(stack)), settings_(settings) {}

IkEvaluation::IkEvaluation(const IkProblem& problem)
    : problem_(problem),
      rcm_(problem.rcm()),
      data_(problem.model()),
      fk_q_(problem.num_joints()),
      jacobians_(problem.model(), kJacobianCacheFrames),
      manipulability_workspace_(problem.num_joints()),
      own_rcm_state_(problem.model()),
      own_gradient_(problem.num_joints()),
      qdot_lower_(problem.num_joints()),
      qdot_upper_(problem.num_joints()) {
  own_gradient_.setZero();
  qdot_lower_.setZero();
  qdot_upper_.setZero();
  for (const auto& level : stack().levels) {
    std::vector<TaskRows> rows;
    for (const StackTask& t : level) rows.push_back(MakeRows(t));
    level_rows_.push_back(std::move(rows));
  }
  for (const StackTask& t : stack().constraints) constraint_rows_.push_back(MakeRows(t));
  level_error_ratios_.assign(level_rows_.size(), 0.0);
  // The first task of each kind that reports what the accessors do.
  for (std::size_t k = 0; k < level_rows_.size(); ++k) {
    for (std::size_t i = 0; i < level_rows_[k].size(); ++i) {
      const Task* task = stack().levels[k][i].task.get();
      const TaskRows* rows = &level_rows_[k][i];
      if (const auto* rcm = dynamic_cast<const RcmTask*>(task)) {
        if (!rcm_rows_ && rcm_ && rcm->pre_frame() == rcm_->pre_frame &&
            rcm->post_frame() == rcm_->post_frame) {
          rcm_rows_ = rows;
          rcm_state_ = &RcmTask::State(*rows->workspace);
        }
      } else if (const auto* pose = dynamic_cast<const PoseTask*>(task)) {
        if (!pose_rows_ && pose->variant() == PoseVariant::kFull) pose_rows_ = rows;
      } else if (const auto* m = dynamic_cast<const ManipulabilityTask*>(task)) {
        if (!manipulability_rows_ && m->manipulability_kind() == ManipulabilityKind::kFull) {
          manipulability_rows_ = rows;
          gradient_ = &ManipulabilityTask::Gradient(*rows->workspace);
        }
      }
    }
  }
}

IkEvaluation::TaskRows IkEvaluation::MakeRows(const StackTask& t) const {
  TaskRows rows;
  rows.value.setZero(t.task->rows());
  rows.jacobian.setZero(t.task->rows(), num_joints());
  rows.extra_value.setZero(t.task->max_extra_rows());
  rows.extra_jacobian.setZero(t.task->max_extra_rows(), num_joints());
  rows.workspace = t.task->MakeWorkspace(model());
  return rows;
}

void IkEvaluation::SetTrocar(const Vector3& p_trocar_B) {
  if (rcm_) rcm_->p_trocar_B = p_trocar_B;
}

void IkEvaluation::EvaluateStack(const Eigen::Ref<const VectorX>& q, const Pose& X_BEd,
                                 bool with_jacobian, bool with_objectives) {
  const Vector3 trocar = rcm_ ? rcm_->p_trocar_B : Vector3::Zero();
  const std::uint64_t configuration = jacobians_.configuration();
  const TaskContext context{model(), data_,         q,           X_BEd,
                            trocar,  with_jacobian, &jacobians_, configuration};
  const TaskContext value_context{model(), data_, q,           X_BEd,
                                  trocar,  false, &jacobians_, configuration};
  min_clearance_ = std::numeric_limits<double>::infinity();
  auto evaluate = [&](const StackTask& t, TaskRows& rows) {
    const bool objective = t.task->kind() == TaskKind::kObjective;
    const TaskContext& task_context = objective && !with_objectives ? value_context : context;
    rows.valid = t.task->Evaluate(task_context, *rows.workspace, rows.value, rows.jacobian);
    rows.extra_rows = rows.valid && rows.extra_value.size() > 0
                          ? t.task->EvaluateExtra(task_context, *rows.workspace, rows.extra_value,
                                                  rows.extra_jacobian)
                          : 0;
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

void IkEvaluation::Evaluate(const Eigen::Ref<const VectorX>& q, const Pose& X_BEd, bool with_tasks,
                            bool with_objectives) {
  const Model& model = problem_.model();
  const int tip = model.tip_frame();
  if (!fk_valid_ || (fk_q_.array() != q.array()).any()) {
    ForwardKinematics(model, data_, q);
    fk_q_ = q;
    fk_valid_ = true;
    jacobians_.Invalidate();
  }
  EvaluateStack(q, X_BEd, with_tasks, with_objectives);
  UpdateErrorRatios();
  pose_error_ = pose_rows_ ? pose_rows_->value.norm() : PoseError(data_.X_BF[tip], X_BEd).norm();
  if (rcm_rows_) {
    rcm_valid_ = rcm_rows_->valid;
  } else if (rcm_) {
    rcm_valid_ = ComputeRcm(model, data_, *rcm_, own_rcm_state_, with_tasks);
  }
  if (manipulability_rows_) {
    manipulability_ = ManipulabilityTask::Manipulability(*manipulability_rows_->workspace);
  } else {
    const Matrix6X& J_ee = jacobians_.Get(model, data_, tip);
    manipulability_ = with_tasks && with_objectives
                          ? ManipulabilityAndGradient(J_ee, ManipulabilityKind::kFull,
                                                      manipulability_workspace_, own_gradient_)
                          : Manipulability(J_ee);
  }
  if (!with_tasks) return;
  const double inv_dt = 1.0 / settings().dt;
  qdot_lower_ = ((model.lower_limits() - q) * inv_dt).cwiseMax(-model.velocity_limits());
  qdot_upper_ = ((model.upper_limits() - q) * inv_dt).cwiseMin(model.velocity_limits());
}

void IkEvaluation::UpdateErrorRatios() {
  // max over the blocking tasks of error / tolerance: of each level, of every
  // task and constraint, of the inequalities alone.
  error_ratio_ = 0.0;
  inequality_error_ratio_ = 0.0;
  auto add = [&](const StackTask& t, const TaskRows& rows, double* level_ratio) {
    if (!t.blocks_convergence()) return;
    const double ratio = rows.error / t.tolerance;
    error_ratio_ = std::max(error_ratio_, ratio);
    if (level_ratio != nullptr) *level_ratio = std::max(*level_ratio, ratio);
    if (t.task->kind() == TaskKind::kInequality) {
      inequality_error_ratio_ = std::max(inequality_error_ratio_, ratio);
    }
  };
  for (std::size_t k = 0; k < level_rows_.size(); ++k) {
    level_error_ratios_[k] = 0.0;
    for (std::size_t i = 0; i < level_rows_[k].size(); ++i) {
      add(stack().levels[k][i], level_rows_[k][i], &level_error_ratios_[k]);
    }
  }
  for (std::size_t j = 0; j < constraint_rows_.size(); ++j) {
    add(stack().constraints[j], constraint_rows_[j], nullptr);
  }
}

Shortfall IkEvaluation::shortfall() const {
  const auto ratio = [](double r) {
    return r >= 0.0 ? r : std::numeric_limits<double>::infinity();
  };
  Shortfall s;
  s.violation = std::max(0.0, ratio(inequality_error_ratio_) - 1.0);
  if (level_error_ratios_.size() > 1) s.top = std::max(1.0, ratio(level_error_ratios_[0]));
  s.largest = ratio(error_ratio_);
  return s;
}

bool IkEvaluation::Converged() const {
  if (has_rcm() && !rcm_valid_) return false;
  auto met = [](const StackTask& t, const TaskRows& rows) {
    return rows.valid && (!t.blocks_convergence() || rows.error < t.tolerance);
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
