// A clearance constraint (issue 12): a point of the robot, or a segment
// between two points of it, keeps at least `min` from an obstacle.
//
//   c = d(q) - min >= 0   (1 row),
//
// the robot side: a point p = origin of a chain frame, or the segment
// [a, b] between the origins of two chain frames (e.g. the tool shaft);
// the obstacle: a sphere (centre o, radius r) or a half-space bounded by a
// plane (point o, unit normal n pointing to the free side):
//
//   point   / sphere:     d = |p - o| - r,            dd/dq = u^T J_p,  u = (p - o)/|p - o|
//   point   / half-space: d = n^T (p - o),            dd/dq = n^T J_p
//   segment / sphere:     p* = a + t* (b - a), t* = clamp((o - a).(b - a)/|b - a|^2, 0, 1),
//                         d = |p* - o| - r,           dd/dq = u^T ((1 - t*) J_a + t* J_b)
//                         (at an interior t* the derivative through t* vanishes)
//   segment / half-space: d = min(n^T (a - o), n^T (b - o)), the nearer end's row
//
// with J_p the linear (3 x n) part of a frame Jacobian, base frame. Inside a
// sphere's centre (|p - o| = 0) d is not differentiable and Evaluate fails.
// The differential solvers take it as J qdot >= -K_damper c, a velocity
// damper in the spirit of Faverjon and Tournassoud: the distance may shrink
// at most by the fraction K_damper of the clearance left per step.
#pragma once

#include <string>

#include "rcmik/tasks/task.h"

namespace rcmik {

struct Sphere {
  Vector3 center_B = Vector3::Zero();  // m, base frame
  double radius = 0.0;                 // m, >= 0
};
struct HalfSpace {
  Vector3 point_B = Vector3::Zero();    // m, a point of the plane, base frame
  Vector3 normal_B = Vector3::UnitZ();  // unit, pointing to the free side
};

class DistanceTask final : public Task {
 public:
  enum class Obstacle { kSphere, kHalfSpace };

  // A point (frame_b empty) or a segment from frame_a to frame_b. Throws
  // InputError naming the link or field (a link not on the chain, a
  // non-finite min, a non-finite or negative radius, a zero normal). A
  // negative min allows that much penetration.
  static DistanceTask ToSphere(const Model& model, const std::string& frame_a,
                               const std::string& frame_b, const Sphere& sphere, double min);
  static DistanceTask ToHalfSpace(const Model& model, const std::string& frame_a,
                                  const std::string& frame_b, const HalfSpace& plane, double min);

  std::string_view type() const override { return "distance"; }
  TaskKind kind() const override { return TaskKind::kInequality; }
  int rows() const override { return 1; }
  std::unique_ptr<TaskWorkspace> MakeWorkspace(const Model& model) const override;
  bool Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                Eigen::Ref<MatrixX> jacobian) const override;

  bool is_segment() const { return frame_b_ >= 0; }
  double min_distance() const { return min_; }

 private:
  DistanceTask(const Model& model, const std::string& frame_a, const std::string& frame_b,
               double min);

  Obstacle obstacle_ = Obstacle::kSphere;
  int frame_a_ = -1, frame_b_ = -1;
  Sphere sphere_;
  HalfSpace plane_;
  double min_ = 0.0;
};

}  // namespace rcmik
