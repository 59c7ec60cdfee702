#include "rcmik/kinematics/rcm.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rcmik/kinematics/input_error.h"

namespace rcmik {

RcmGeometry RcmGeometry::FromLinks(const Model& model, const std::string& pre_link,
                                   const std::string& post_link, const Vector3& p_trocar_B) {
  RcmGeometry rcm;
  rcm.pre_frame = model.FrameIndex(pre_link);
  rcm.post_frame = model.FrameIndex(post_link);
  if (rcm.post_frame <= rcm.pre_frame) {
    throw InputError(model.source() + ": shaft link '" + post_link +
                     "' must come after shaft link '" + pre_link + "' on the chain");
  }
  // Shaft links whose origins coincide at every q (only fixed joints
  // without an offset between them, or revolute ones about the origin):
  // the shaft line is undefined everywhere (every solve had ended
  // numerical_error; a helper's sweep). Tried at three configurations
  // spread over the joint ranges (rad for continuous joints).
  const int n = model.num_joints();
  bool apart = false;
  for (const double fraction : {0.31, 0.57, 0.83}) {
    VectorX q(n);
    for (int j = 0; j < n; ++j) {
      const double lower = model.lower_limits()[j], upper = model.upper_limits()[j];
      q[j] = std::isfinite(lower) && std::isfinite(upper) ? lower + fraction * (upper - lower)
                                                          : 4.0 * fraction;
    }
    apart |= ShaftDefinedAt(model, rcm, q);
  }
  if (!apart) {
    throw InputError(model.source() + ": shaft links '" + pre_link + "' and '" + post_link +
                     "' have the same origin at every configuration (only fixed joints without "
                     "an offset, or revolute joints about that origin, between them): the shaft "
                     "line is undefined; choose links whose origins lie apart on the shaft");
  }
  if (!p_trocar_B.allFinite()) throw InputError("trocar position is not finite");
  rcm.p_trocar_B = p_trocar_B;
  rcm.pre_link = pre_link;
  rcm.post_link = post_link;
  return rcm;
}

RcmState::RcmState(const Model& model)
    : J_rcm(3, model.num_joints()), J_pre(6, model.num_joints()), J_post(6, model.num_joints()) {
  J_rcm.setZero();
  J_pre.setZero();
  J_post.setZero();
}

bool ShaftDefinedAt(const Model& model, const RcmGeometry& rcm, const Eigen::Ref<const VectorX>& q,
                    double* shaft_length) {
  Data data(model);
  ForwardKinematics(model, data, q);
  RcmState state(model);
  const bool defined = ComputeRcm(model, data, rcm, state, /*with_jacobian=*/false);
  if (shaft_length != nullptr) *shaft_length = state.shaft_length;
  return defined;
}

bool ComputeRcm(const Model& model, const Data& data, const RcmGeometry& rcm, RcmState& state,
                bool with_jacobian) {
  return ComputeRcm(model, data, rcm.pre_frame, rcm.post_frame, rcm.p_trocar_B, state,
                    with_jacobian);
}

bool ComputeRcm(const Model& model, const Data& data, int pre_frame, int post_frame,
                const Vector3& p_trocar_B, RcmState& state, bool with_jacobian) {
  const Vector3 p_pre = data.X_BF[pre_frame].translation();
  const Vector3 p_s = data.X_BF[post_frame].translation() - p_pre;
  state.shaft_length = p_s.norm();
  if (!(state.shaft_length >= kMinShaftLength)) {
    state.error = std::numeric_limits<double>::infinity();
    state.segment_error = state.error;
    state.J_rcm.setZero();
    return false;
  }
  const Vector3 s = p_s / state.shaft_length;
  state.shaft_direction_B = s;
  const Vector3 r = p_trocar_B - p_pre;
  const double along = s.dot(r);
  state.p_rcm_B = p_pre + along * s;
  state.residual_B = p_trocar_B - state.p_rcm_B;
  state.error = state.residual_B.norm();
  state.shaft_fraction = along / state.shaft_length;
  state.beyond_shaft = std::max({0.0, -along, along - state.shaft_length});
  state.segment_error = std::hypot(state.error, state.beyond_shaft);
  if (!with_jacobian) return true;

  // Eqs. 15-16: J_rcm = P J_pre + (s r^T + (s.r) I) P (J_post - J_pre) / |p_s|, P = I - s s^T.
  FrameJacobian(model, data, pre_frame, state.J_pre);
  FrameJacobian(model, data, post_frame, state.J_post);
  const Matrix3 P = Matrix3::Identity() - s * s.transpose();
  const Matrix3 M = (s * r.transpose() + along * Matrix3::Identity()) * P / state.shaft_length;
  state.J_rcm.noalias() = (P - M) * state.J_pre.topRows<3>();
  state.J_rcm.noalias() += M * state.J_post.topRows<3>();
  return true;
}

Eigen::Matrix<double, 3, 2> ShaftNormalBasis(const Vector3& s) {
  Eigen::Index axis = 0;
  s.cwiseAbs().minCoeff(&axis);
  Eigen::Matrix<double, 3, 2> U;
  U.col(0) = (Vector3::Unit(axis) - s[axis] * s).normalized();
  U.col(1) = s.cross(U.col(0));
  return U;
}

}  // namespace rcmik
