#include "rcmik/tasks/rcm_task.h"

namespace rcmik {
namespace {

struct RcmWorkspace final : TaskWorkspace {
  explicit RcmWorkspace(const Model& model) : state(model) {}
  RcmState state;
  std::optional<Eigen::Matrix<double, 3, 2>> frozen_basis;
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
  const Eigen::Matrix<double, 3, 2> U =
      ws.frozen_basis ? *ws.frozen_basis : ShaftNormalBasis(ws.state.shaft_direction_B);
  value.noalias() = U.transpose() * ws.state.residual_B;
  if (ctx.with_jacobian) jacobian.noalias() = -U.transpose() * ws.state.J_rcm;
  return true;
}

}  // namespace rcmik
