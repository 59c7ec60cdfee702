#include "rcmik/tasks/rcm_task.h"

namespace rcmik {
namespace {

struct RcmWorkspace final : TaskWorkspace {
  explicit RcmWorkspace(const Model& model) : state(model) {}
  RcmState state;
  std::optional<Eigen::Matrix<double, 3, 2>> frozen_basis;
  // Past an end at the last Evaluate (basis taken at q): the third direction
  // e3 of E and d = p_trocar - p_end; beyond_end 0 elsewhere, +1 past p_post,
  // -1 past p_pre.
  int beyond_end = 0;
  Vector3 e3 = Vector3::Zero(), d = Vector3::Zero();
};

}  // namespace

RcmTask::RcmTask(const Model& model, const std::string& shaft_from, const std::string& shaft_to) {
  // FromLinks validates the links and their order (the trocar is per point).
  const RcmGeometry geometry = RcmGeometry::FromLinks(model, shaft_from, shaft_to, Vector3::Zero());
  pre_frame_ = geometry.pre_frame;
  post_frame_ = geometry.post_frame;
}

std::unique_ptr<TaskWorkspace> RcmTask::MakeWorkspace(const Model& model) const {
  return std::make_unique<RcmWorkspace>(model);
}

void RcmTask::FreezeBasis(TaskWorkspace& workspace, const std::optional<Vector3>& shaft_direction) {
  auto& ws = static_cast<RcmWorkspace&>(workspace);
  if (shaft_direction) {
    ws.frozen_basis = ShaftNormalBasis(shaft_direction->normalized());
  } else {
    ws.frozen_basis.reset();
  }
}

const RcmState& RcmTask::State(const TaskWorkspace& workspace) {
  return static_cast<const RcmWorkspace&>(workspace).state;
}

bool RcmTask::Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                       Eigen::Ref<MatrixX> jacobian) const {
  auto& ws = static_cast<RcmWorkspace&>(workspace);
  if (!ComputeRcm(ctx.model, ctx.data, pre_frame_, post_frame_, ctx.p_trocar_B, ws.state,
                  ctx.with_jacobian)) {
    return false;
  }
  const RcmState& st = ws.state;
  const Vector3& s = st.shaft_direction_B;
  ws.beyond_end = 0;
  if (!ws.frozen_basis && st.beyond_shaft > 0.0) {
    // The trocar projects past an end of the shaft: the rows measure it from
    // that end, d = p_trocar - p_end (|d| = e_seg), along e1 = d / |d| and
    // e2 perpendicular to d and the shaft, so that a step pulls the end back
    // over the trocar (insertion) rather than only the line through it. At
    // the end itself the rows are a rotation of the line's (the same span,
    // perpendicular to s, and the same Jacobian there: docs/tasks.md).
    const bool past_post = st.shaft_fraction > 1.0;
    const Vector3 d = st.residual_B + (past_post ? st.beyond_shaft : -st.beyond_shaft) * s;
    Eigen::Matrix<double, 3, 2> E;
    E.col(0) = d / d.norm();
    const Vector3 side = s.cross(E.col(0));
    E.col(1) =
        side.norm() > 1e-9 ? Vector3(side.normalized()) : Vector3(ShaftNormalBasis(s).col(0));
    value.noalias() = E.transpose() * d;
    if (ctx.with_jacobian) {
      jacobian.noalias() = -E.transpose() * (past_post ? st.J_post : st.J_pre).topRows<3>();
    }
    ws.beyond_end = past_post ? 1 : -1;
    ws.e3 = E.col(0).cross(E.col(1));
    ws.d = d;
    return true;
  }
  const Eigen::Matrix<double, 3, 2> U = ws.frozen_basis ? *ws.frozen_basis : ShaftNormalBasis(s);
  value.noalias() = U.transpose() * st.residual_B;
  if (ctx.with_jacobian) jacobian.noalias() = -U.transpose() * st.J_rcm;
  return true;
}

int RcmTask::EvaluateExtra(const TaskContext& ctx, const TaskWorkspace& workspace,
                           Eigen::Ref<VectorX> value, Eigen::Ref<MatrixX> jacobian) const {
  const auto& ws = static_cast<const RcmWorkspace&>(workspace);
  if (ws.beyond_end == 0) return 0;
  value[0] = ws.e3.dot(ws.d);
  if (ctx.with_jacobian) {
    const Matrix6X& J_end = ws.beyond_end > 0 ? ws.state.J_post : ws.state.J_pre;
    jacobian.row(0).noalias() = -ws.e3.transpose() * J_end.topRows<3>();
  }
  return 1;
}

double RcmTask::Error(const TaskWorkspace& workspace,
                      const Eigen::Ref<const VectorX>& /*value*/) const {
  return State(workspace).segment_error;
}

}  // namespace rcmik
