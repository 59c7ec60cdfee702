// Joint limits as an inequality task (eq. 17 in position form):
//
//   c = [q - q^-; q^+ - q] >= 0   over the joints with finite limits,
//   dc/dq = [I; -I] (those rows).
//
// The differential solvers already bound qdot by the limits at every level
// (rcmik/problems/ik_problem.h); this task states the same limits for a stack or an
// NLP that takes them as rows.
#pragma once

#include <vector>

#include "rcmik/tasks/task.h"

namespace rcmik {

class JointLimitTask final : public Task {
 public:
  explicit JointLimitTask(const Model& model);

  std::string_view type() const override { return "joint_limits"; }
  TaskKind kind() const override { return TaskKind::kInequality; }
  int rows() const override { return 2 * static_cast<int>(joints_.size()); }
  std::unique_ptr<TaskWorkspace> MakeWorkspace(const Model& model) const override;
  bool Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                Eigen::Ref<MatrixX> jacobian) const override;

 private:
  std::vector<int> joints_;  // joints with two finite limits
  VectorX lower_, upper_;
};

}  // namespace rcmik
