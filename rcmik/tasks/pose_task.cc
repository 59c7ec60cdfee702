#include "rcmik/tasks/pose_task.h"

#include <cmath>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"

namespace rcmik {
namespace {

struct PoseWorkspace final : TaskWorkspace {
  explicit PoseWorkspace(int n) : J(6, n), A(6, n) {
    J.setZero();
    A.setZero();
  }
  Matrix6X J, A;
  double axis_angle = 0.0;  // kAxis: angle between a_E and a_d at the last Evaluate
};

}  // namespace

PoseTask::PoseTask(const Model& model, PoseVariant variant, const Vector3& axis_E)
    : variant_(variant), axis_E_(axis_E), tip_frame_(model.tip_frame()) {
  if (!axis_E.allFinite() || axis_E.norm() < 1e-9) {
    throw InputError("pose: axis must be a finite non-zero vector");
  }
  axis_E_.normalize();
}

std::string_view PoseTask::type() const {
  switch (variant_) {
    case PoseVariant::kFull:
      return "pose";
    case PoseVariant::kPosition:
      return "position";
    case PoseVariant::kAxis:
      return "axis";
  }
  return "pose";
}

int PoseTask::rows() const {
  return variant_ == PoseVariant::kFull ? 6 : variant_ == PoseVariant::kPosition ? 3 : 5;
}

std::unique_ptr<TaskWorkspace> PoseTask::MakeWorkspace(const Model& model) const {
  return std::make_unique<PoseWorkspace>(model.num_joints());
}

bool PoseTask::Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                        Eigen::Ref<MatrixX> jacobian) const {
  auto& ws = static_cast<PoseWorkspace&>(workspace);
  const Pose& X_BE = ctx.data.X_BF[tip_frame_];
  const Matrix6X& J = ctx.with_jacobian ? ctx.FrameJacobian(tip_frame_, ws.J) : ws.J;
  if (variant_ == PoseVariant::kFull) {
    value = PoseError(X_BE, ctx.X_BEd);
    if (ctx.with_jacobian) {
      PoseErrorJacobian(X_BE, ctx.X_BEd, J, ws.A);
      jacobian = -ws.A;
    }
    return value.allFinite();
  }
  value.head<3>() = ctx.X_BEd.translation() - X_BE.translation();
  if (ctx.with_jacobian) jacobian.topRows(3) = -J.topRows(3);
  if (variant_ == PoseVariant::kAxis) {
    const Vector3 a_E = X_BE.linear() * axis_E_;
    const Vector3 a_d = ctx.X_BEd.linear() * axis_E_;
    const Eigen::Matrix<double, 3, 2> U = ShaftNormalBasis(a_d);
    value.tail<2>() = U.transpose() * a_E;
    // d a_E / dq = w x a_E = -[a_E]x J_w.
    if (ctx.with_jacobian) {
      jacobian.bottomRows(2).noalias() = -(U.transpose() * Skew(a_E)) * J.bottomRows(3);
    }
    ws.axis_angle = std::atan2(a_E.cross(a_d).norm(), a_E.dot(a_d));
  }
  return value.allFinite();
}

double PoseTask::Error(const TaskWorkspace& workspace,
                       const Eigen::Ref<const VectorX>& value) const {
  if (variant_ != PoseVariant::kAxis) return value.norm();
  const double angle = static_cast<const PoseWorkspace&>(workspace).axis_angle;
  return std::sqrt(value.head<3>().squaredNorm() + angle * angle);
}

}  // namespace rcmik
