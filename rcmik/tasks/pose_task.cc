#include "rcmik/tasks/pose_task.h"

#include <cmath>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"

namespace rcmik {
namespace {

// Below this |U^T a_E| (sin of the axis angle) the axis error takes its
// limits at the target and at the opposite axis.
constexpr double kAxisDegenerate = 1e-12;
// A tool axis shorter than this is taken for zero.
constexpr double kMinAxisNorm = 1e-9;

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
  if (!UnitDirection(axis_E, kMinAxisNorm, axis_E_)) {
    throw InputError("axis: the tool axis must be a finite non-zero vector");
  }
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
    // v = theta w / |w|, w = U^T a_E (|w| = sin theta, c = a_d . a_E =
    // cos theta): a_E's geodesic offset from a_d on the unit sphere, in the
    // basis U. |v| = theta grows to pi at the opposite axis, so a step
    // always turns the axis toward a_d; w alone vanishes there too and
    // made the opposite axis an equilibrium the solvers settled on.
    const Eigen::Vector2d w = U.transpose() * a_E;
    const double s = w.norm();
    const double c = a_d.dot(a_E);
    const double theta = std::atan2(s, c);
    ws.axis_angle = theta;
    // dv/da_E = (theta/s) (I - u u^T) U^T + u (c u^T U^T - s a_d^T), u = w/s;
    // near the target (s -> 0, c -> 1) it tends to U^T, and at the opposite
    // axis (s = 0, c < 0) u is taken along U's first column, where the
    // perpendicular part is left out (it is unbounded there).
    Eigen::Matrix<double, 2, 3> dv;
    if (s > kAxisDegenerate) {
      const Eigen::Vector2d u = w / s;
      const double ratio = theta / s;
      value.tail<2>() = theta * u;
      if (ctx.with_jacobian) {
        dv.noalias() = ratio * ((Eigen::Matrix2d::Identity() - u * u.transpose()) * U.transpose());
        dv.noalias() += u * (c * (u.transpose() * U.transpose()) - s * a_d.transpose());
      }
    } else if (c > 0.0) {
      value.tail<2>() = w;
      dv = U.transpose();
    } else {
      const Eigen::Vector2d u = Eigen::Vector2d::UnitX();
      value.tail<2>() = theta * u;
      dv.noalias() = c * (u * (u.transpose() * U.transpose()));
    }
    // d a_E / dq = w x a_E = -[a_E]x J_w.
    if (ctx.with_jacobian) {
      jacobian.bottomRows(2).noalias() = -(dv * Skew(a_E)) * J.bottomRows(3);
    }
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
