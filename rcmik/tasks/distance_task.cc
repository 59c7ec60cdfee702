#include "rcmik/tasks/distance_task.h"

#include <algorithm>
#include <cmath>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/se3.h"

namespace rcmik {
namespace {

struct DistanceWorkspace final : TaskWorkspace {
  explicit DistanceWorkspace(int n) : J_a(6, n), J_b(6, n) {
    J_a.setZero();
    J_b.setZero();
  }
  Matrix6X J_a, J_b;
};

// |p - o| below this has no direction: the distance is not differentiable
// there, and its rows take one of its subgradients (Evaluate).
constexpr double kMinCentreDistance = 1e-12;

}  // namespace

DistanceTask::DistanceTask(const Model& model, const std::string& frame_a,
                           const std::string& frame_b, double min)
    : frame_a_(TaskFrame(model, "distance.frame", frame_a)),
      frame_b_(frame_b.empty() ? -1 : TaskFrame(model, "distance.segment", frame_b)),
      min_(min) {
  if (!std::isfinite(min)) throw InputError("distance.min: must be a finite number");
  if (frame_b_ == frame_a_) {
    throw InputError("distance.segment: both ends are link '" + frame_a +
                     "' (a point: give frame: " + frame_a + ")");
  }
}

DistanceTask DistanceTask::ToSphere(const Model& model, const std::string& frame_a,
                                    const std::string& frame_b, const Sphere& sphere, double min) {
  DistanceTask task(model, frame_a, frame_b, min);
  if (!sphere.center_B.allFinite()) throw InputError("distance.sphere.center: must be finite");
  if (!std::isfinite(sphere.radius) || sphere.radius < 0.0) {
    throw InputError("distance.sphere.radius: must be a finite number >= 0");
  }
  task.obstacle_ = Obstacle::kSphere;
  task.sphere_ = sphere;
  return task;
}

DistanceTask DistanceTask::ToHalfSpace(const Model& model, const std::string& frame_a,
                                       const std::string& frame_b, const HalfSpace& plane,
                                       double min) {
  DistanceTask task(model, frame_a, frame_b, min);
  if (!plane.point_B.allFinite()) throw InputError("distance.plane.point: must be finite");
  Vector3 normal;
  if (!UnitDirection(plane.normal_B, 1e-9, normal)) {
    throw InputError("distance.plane.normal: must be a finite non-zero vector");
  }
  task.obstacle_ = Obstacle::kHalfSpace;
  task.plane_ = {plane.point_B, normal};
  return task;
}

std::unique_ptr<TaskWorkspace> DistanceTask::MakeWorkspace(const Model& model) const {
  return std::make_unique<DistanceWorkspace>(model.num_joints());
}

bool DistanceTask::Evaluate(const TaskContext& ctx, TaskWorkspace& workspace,
                            Eigen::Ref<VectorX> value, Eigen::Ref<MatrixX> jacobian) const {
  auto& ws = static_cast<DistanceWorkspace&>(workspace);
  const Vector3 a = ctx.data.X_BF[frame_a_].translation();
  const Vector3 b = is_segment() ? Vector3(ctx.data.X_BF[frame_b_].translation()) : a;
  const Matrix6X* J_a = &ws.J_a;
  const Matrix6X* J_b = &ws.J_b;
  if (ctx.with_jacobian) {
    J_a = &ctx.FrameJacobian(frame_a_, ws.J_a);
    if (is_segment()) J_b = &ctx.FrameJacobian(frame_b_, ws.J_b);
  }

  if (obstacle_ == Obstacle::kHalfSpace) {
    const double d_a = plane_.normal_B.dot(a - plane_.point_B);
    const double d_b = plane_.normal_B.dot(b - plane_.point_B);
    const bool use_a = !is_segment() || d_a <= d_b;
    value[0] = (use_a ? d_a : d_b) - min_;
    if (ctx.with_jacobian) {
      jacobian.row(0).noalias() = plane_.normal_B.transpose() * (use_a ? *J_a : *J_b).topRows(3);
    }
    return true;
  }
  // Sphere: the closest point of the segment to the centre.
  const Vector3 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t =
      length2 > 0.0 ? std::clamp((sphere_.center_B - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  const Vector3 p = a + t * ab;
  const Vector3 offset = p - sphere_.center_B;
  const double centre_distance = offset.norm();
  // At the centre every unit direction is a subgradient of |p - o|: one
  // across the segment (the base axis least along it, crossed with it), or
  // the base's z for a point. The value, -radius - min, is well defined (it
  // had made the point numerical_error, its clearance unreported).
  Vector3 u = offset / centre_distance;
  if (centre_distance < kMinCentreDistance) {
    u = Vector3::UnitZ();
    if (length2 > 0.0) {
      Eigen::Index axis = 0;
      ab.cwiseAbs().minCoeff(&axis);
      u = ab.cross(Vector3::Unit(axis)).normalized();
    }
  }
  value[0] = centre_distance - sphere_.radius - min_;
  if (!ctx.with_jacobian) return true;
  jacobian.row(0).noalias() = (1.0 - t) * u.transpose() * J_a->topRows(3);
  if (is_segment()) jacobian.row(0).noalias() += t * u.transpose() * J_b->topRows(3);
  return true;
}

}  // namespace rcmik
