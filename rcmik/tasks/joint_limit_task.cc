#include "rcmik/tasks/joint_limit_task.h"

#include <cmath>

namespace rcmik {

JointLimitTask::JointLimitTask(const Model& model) {
  for (int i = 0; i < model.num_joints(); ++i) {
    if (std::isfinite(model.lower_limits()[i]) && std::isfinite(model.upper_limits()[i])) {
      joints_.push_back(i);
    }
  }
  lower_ = model.lower_limits();
  upper_ = model.upper_limits();
}

std::unique_ptr<TaskWorkspace> JointLimitTask::MakeWorkspace(const Model& /*model*/) const {
  return std::make_unique<TaskWorkspace>();
}

bool JointLimitTask::Evaluate(const TaskContext& ctx, TaskWorkspace& /*workspace*/,
                              Eigen::Ref<VectorX> value, Eigen::Ref<MatrixX> jacobian) const {
  const int k = static_cast<int>(joints_.size());
  if (ctx.with_jacobian) jacobian.setZero();
  for (int r = 0; r < k; ++r) {
    const int i = joints_[r];
    value[r] = ctx.q[i] - lower_[i];
    value[k + r] = upper_[i] - ctx.q[i];
    if (!ctx.with_jacobian) continue;
    jacobian(r, i) = 1.0;
    jacobian(k + r, i) = -1.0;
  }
  return true;
}

}  // namespace rcmik
