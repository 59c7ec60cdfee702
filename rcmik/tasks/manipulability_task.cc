#include "rcmik/tasks/manipulability_task.h"

#include <algorithm>
#include <cmath>

namespace rcmik {
namespace {

struct ManipulabilityTaskWorkspace final : TaskWorkspace {
  explicit ManipulabilityTaskWorkspace(int n) : J(6, n), gradient(n), scratch(n) {
    J.setZero();
    gradient.setZero();
  }
  Matrix6X J;
  VectorX gradient;
  ManipulabilityWorkspace scratch;
  double m = 0.0;
  // TaskContext::configuration of m (and of the gradient if has_gradient).
  std::uint64_t configuration = 0;
  bool has_gradient = false;
};

}  // namespace

ManipulabilityTask::ManipulabilityTask(const Model& model, ManipulabilityKind kind)
    : kind_(kind), tip_frame_(model.tip_frame()) {}

std::string_view ManipulabilityTask::type() const {
  return kind_ == ManipulabilityKind::kFull ? "manipulability" : "translational_manipulability";
}

std::unique_ptr<TaskWorkspace> ManipulabilityTask::MakeWorkspace(const Model& model) const {
  return std::make_unique<ManipulabilityTaskWorkspace>(model.num_joints());
}

double ManipulabilityTask::Manipulability(const TaskWorkspace& workspace) {
  return static_cast<const ManipulabilityTaskWorkspace&>(workspace).m;
}

const VectorX& ManipulabilityTask::Gradient(const TaskWorkspace& workspace) {
  return static_cast<const ManipulabilityTaskWorkspace&>(workspace).gradient;
}

bool ManipulabilityTask::Evaluate(const TaskContext& ctx, TaskWorkspace& workspace,
                                  Eigen::Ref<VectorX> value, Eigen::Ref<MatrixX> jacobian) const {
  auto& ws = static_cast<ManipulabilityTaskWorkspace&>(workspace);
  // At a configuration evaluated before (a trial, then the step from it), m
  // and the gradient are those computed there.
  const bool same = ctx.configuration != 0 && ctx.configuration == ws.configuration;
  if (!ctx.with_jacobian) {
    if (!same) {
      ws.m = rcmik::Manipulability(ctx.FrameJacobian(tip_frame_, ws.J), kind_);
      ws.configuration = ctx.configuration;
      ws.has_gradient = false;
    }
    value[0] = std::log(std::max(ws.m, kMinManipulability));
    return std::isfinite(value[0]);
  }
  if (!same || !ws.has_gradient) {
    ws.m = ManipulabilityAndGradient(ctx.FrameJacobian(tip_frame_, ws.J), kind_, ws.scratch,
                                     ws.gradient);
    ws.configuration = ctx.configuration;
    ws.has_gradient = true;
  }
  const double m = std::max(ws.m, kMinManipulability);
  value[0] = std::log(m);
  jacobian.row(0) = ws.gradient.transpose() / m;
  return std::isfinite(value[0]) && ws.gradient.allFinite();
}

}  // namespace rcmik
