// The RCM task (eqs. 15-17): the tool shaft, the line through the origins of
// two chain frames, passes through the trocar.
//
//   c = U^T (p_trocar - p_rcm)   (2 rows),   dc/dq = -U^T J_rcm,
//
// U = ShaftNormalBasis(s): the two directions perpendicular to the shaft,
// where p_trocar - p_rcm always lies (p_rcm is the closest point of the line),
// so |c| = e_rcm. U is taken at q (the differential solvers; its own
// derivative multiplies the residual and vanishes at c = 0), or frozen at a
// given shaft direction with FreezeBasis (the NLP backends, whose constraint
// Jacobian must be exact: docs/nlp_solvers.md).
//
// Its error (Error, what convergence is checked on) is the distance to the
// shaft segment, e_seg (rcm.h): a trocar that only the shaft's line passes,
// beyond an end of the segment, does not meet the RCM. There, with the basis
// taken at q, the rows measure the trocar from that end,
//   c = E^T (p_trocar - p_end),  dc/dq = -E^T J_end (linear part),
// E = [d / |d|, perpendicular to d and s], d = p_trocar - p_end, so that a
// step pulls the shaft back over the trocar (docs/tasks.md); with a frozen
// basis they stay the line's. Two rows leave the third direction of d free
// to first order, which a lower level's pull (a pose the RCM does not allow)
// takes; the differential solvers add it there (EvaluateExtra).
#pragma once

#include <optional>
#include <string>

#include "rcmik/kinematics/rcm.h"
#include "rcmik/tasks/task.h"

namespace rcmik {

class RcmTask final : public Task {
 public:
  // The shaft from the origin of `shaft_from` to that of `shaft_to`; throws
  // InputError if a link is not on the chain or shaft_to is not below it.
  RcmTask(const Model& model, const std::string& shaft_from, const std::string& shaft_to);

  std::string_view type() const override { return "rcm"; }
  TaskKind kind() const override { return TaskKind::kEquality; }
  int rows() const override { return 2; }
  std::unique_ptr<TaskWorkspace> MakeWorkspace(const Model& model) const override;
  bool Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                Eigen::Ref<MatrixX> jacobian) const override;
  double Error(const TaskWorkspace& workspace,
               const Eigen::Ref<const VectorX>& value) const override;
  // Past an end (basis taken at q), the third row e3^T d, e3 = e1 x e2
  // (value 0, Jacobian -e3^T J_end): with the two rows it pins the end to
  // the trocar (docs/tasks.md).
  int max_extra_rows() const override { return 1; }
  int EvaluateExtra(const TaskContext& ctx, const TaskWorkspace& workspace,
                    Eigen::Ref<VectorX> value, Eigen::Ref<MatrixX> jacobian) const override;

  // Evaluate then uses the basis of this shaft direction instead of the
  // current one (nullopt: back to the current one).
  static void FreezeBasis(TaskWorkspace& workspace, const std::optional<Vector3>& shaft_direction);
  // The full RCM state (p_rcm, e_rcm, shaft) of the last Evaluate (J_rcm
  // only from one with the Jacobian).
  static const RcmState& State(const TaskWorkspace& workspace);

  int pre_frame() const { return pre_frame_; }
  int post_frame() const { return post_frame_; }

 private:
  int pre_frame_ = -1, post_frame_ = -1;
};

}  // namespace rcmik
