#include "rcmik/tasks/posture_task.h"

#include "rcmik/kinematics/input_error.h"

namespace rcmik {

PostureTask::PostureTask(const Model& model, const VectorX& q_ref) : q_ref_(q_ref) {
  model.CheckConfiguration(q_ref, "posture.reference");
  for (int i = 0; i < model.num_joints(); ++i) {
    if (q_ref[i] < model.lower_limits()[i] || q_ref[i] > model.upper_limits()[i]) {
      throw InputError("posture.reference: joint '" + model.joints()[i].name +
                       "' is outside its limits");
    }
  }
}

std::unique_ptr<TaskWorkspace> PostureTask::MakeWorkspace(const Model& /*model*/) const {
  return std::make_unique<TaskWorkspace>();
}

bool PostureTask::Evaluate(const TaskContext& ctx, TaskWorkspace& /*workspace*/,
                           Eigen::Ref<VectorX> value, Eigen::Ref<MatrixX> jacobian) const {
  value = q_ref_ - ctx.q;
  if (!ctx.with_jacobian) return true;
  jacobian.setZero();
  jacobian.diagonal().setConstant(-1.0);
  return true;
}

}  // namespace rcmik
