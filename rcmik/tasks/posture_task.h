// A joint posture task: the joints stay near a reference configuration,
//
//   c = q_ref - q   (n rows),   dc/dq = -I,
//
// an equality meant for a low-priority level (soft, weighted), e.g. to keep
// the redundancy away from the limits or near a nominal configuration.
#pragma once

#include "rcmik/tasks/task.h"

namespace rcmik {

class PostureTask final : public Task {
 public:
  // Throws InputError if q_ref has the wrong size, a non-finite value or lies
  // outside the joint limits.
  PostureTask(const Model& model, const VectorX& q_ref);

  std::string_view type() const override { return "posture"; }
  TaskKind kind() const override { return TaskKind::kEquality; }
  int rows() const override { return static_cast<int>(q_ref_.size()); }
  std::unique_ptr<TaskWorkspace> MakeWorkspace(const Model& model) const override;
  bool Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                Eigen::Ref<MatrixX> jacobian) const override;

  const VectorX& reference() const { return q_ref_; }

 private:
  VectorX q_ref_;
};

}  // namespace rcmik
