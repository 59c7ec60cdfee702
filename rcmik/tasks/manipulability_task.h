// The manipulability objective (eqs. 8, 13) on log m, scale-free across
// chains (docs/manipulability.md):
//
//   c = log m(q) (1 row),   dc/dq = grad(m)^T / m,
//
// m = sqrt(det(J J^T)) of the tip's 6 x n Jacobian (kFull, the paper's) or of
// its 3 x n linear part (kTranslational). At a singular configuration
// (m below kMinManipulability) c is log of that floor and the gradient is
// the one at the floor, so a solver can still climb out.
#pragma once

#include "rcmik/kinematics/manipulability.h"
#include "rcmik/tasks/task.h"

namespace rcmik {

class ManipulabilityTask final : public Task {
 public:
  static constexpr double kMinManipulability = 1e-9;

  explicit ManipulabilityTask(const Model& model,
                              ManipulabilityKind kind = ManipulabilityKind::kFull);

  std::string_view type() const override;
  TaskKind kind() const override { return TaskKind::kObjective; }
  int rows() const override { return 1; }
  std::unique_ptr<TaskWorkspace> MakeWorkspace(const Model& model) const override;
  bool Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                Eigen::Ref<MatrixX> jacobian) const override;

  // m itself at the last Evaluate, and grad(m) (n) at the last one with the
  // Jacobian.
  static double Manipulability(const TaskWorkspace& workspace);
  static const VectorX& Gradient(const TaskWorkspace& workspace);
  ManipulabilityKind manipulability_kind() const { return kind_; }

 private:
  ManipulabilityKind kind_;
  int tip_frame_;
};

}  // namespace rcmik
