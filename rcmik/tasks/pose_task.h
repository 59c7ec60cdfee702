// The end-effector pose task (eq. 14) and two reduced variants for tools
// that cannot reach every orientation.
//
//   kFull:     c = e = Log6(X_BE^-1 X_BEd)           (6 rows, body twist),
//              dc/dq = -A with A = PoseErrorJacobian (rcmik/kinematics/se3.h);
//   kPosition: c = p_d - p_E                          (3 rows, base frame),
//              dc/dq = -J_v;
//   kAxis:     c = [p_d - p_E; theta w / |w|]        (5 rows): the position
//              and the direction a_E = R_BE a of a tool axis a (the tip's z
//              axis by default) along the target's a_d = R_BEd a; U spans the
//              plane perpendicular to a_d (ShaftNormalBasis), w = U^T a_E and
//              theta = angle(a_E, a_d): a_E's geodesic offset from a_d in the
//              basis U, |.| = theta (w alone, sin theta, vanishes at the
//              opposite axis too, which the solvers then settled on).
// Error: |e| for kFull (the pose error of every report), |p_d - p_E| for
// kPosition, sqrt(|p_d - p_E|^2 + theta^2) for kAxis.
#pragma once

#include "rcmik/tasks/task.h"

namespace rcmik {

enum class PoseVariant { kFull, kPosition, kAxis };

class PoseTask final : public Task {
 public:
  // The tip frame of the model tracks the target; `axis_E` (unit, tip
  // frame) is the tool axis of kAxis.
  explicit PoseTask(const Model& model, PoseVariant variant = PoseVariant::kFull,
                    const Vector3& axis_E = Vector3::UnitZ());

  std::string_view type() const override;
  TaskKind kind() const override { return TaskKind::kEquality; }
  int rows() const override;
  std::unique_ptr<TaskWorkspace> MakeWorkspace(const Model& model) const override;
  bool Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                Eigen::Ref<MatrixX> jacobian) const override;
  double Error(const TaskWorkspace& workspace,
               const Eigen::Ref<const VectorX>& value) const override;

  PoseVariant variant() const { return variant_; }

 private:
  PoseVariant variant_;
  Vector3 axis_E_;
  int tip_frame_;
};

}  // namespace rcmik
