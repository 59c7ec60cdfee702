// Remote-centre-of-motion geometry (paper eqs. 15-17).
//
// The tool shaft is the line through the origins of two frames on the chain,
// p_pre (before the RCM) and p_post (after it). With p_s = p_post - p_pre,
// s = p_s / |p_s| and r = p_trocar - p_pre:
//   p_rcm   = p_pre + s s^T r                         (closest point to the trocar)
//   e_rcm   = |p_trocar - p_rcm|                      (eq. 17)
//   e_seg   = sqrt(e_rcm^2 + b^2),  b = max(0, -s.r, s.r - |p_s|)
// e_seg is the distance from the trocar to the shaft itself, the segment
// between the two frames: eq. 17's distance to the line while the trocar
// projects onto the segment (b = 0), more where the line alone passes it
// (the instrument out of the port); it is the RCM error that convergence
// checks and reports use.
//   J_rcm   = (I - s s^T) J_pre + (s r^T + (s.r) I) ds/dq      (eq. 15)
//   ds/dq   = (I - s s^T) (J_post - J_pre) / |p_s|              (eq. 16)
// with J_pre, J_post the linear (3 x n) parts of the frame Jacobians. (The
// paper's eq. 16 writes J_pre - J_post with p_s pointing the other way.)
#pragma once

#include <string>

#include "rcmik/kinematics/data.h"

namespace rcmik {

// Where the RCM is: the two shaft frames and the trocar (metres, base frame).
struct RcmGeometry {
  int pre_frame = -1;   // frame index of p_pre (e.g. interface_link)
  int post_frame = -1;  // frame index of p_post (e.g. pitch_link)
  Vector3 p_trocar_B = Vector3::Zero();
  // The frames' links as FromLinks resolved them ("" when set by hand): a
  // solver's Setup refuses a geometry whose indices name other links on its
  // chain (one built for another chain).
  std::string pre_link, post_link;

  // Resolves link names on the model; throws InputError if a link is not on
  // the chain, if post is not below pre, or if the trocar is not finite.
  static RcmGeometry FromLinks(const Model& model, const std::string& pre_link,
                               const std::string& post_link, const Vector3& p_trocar_B);
};

// Per-call results and scratch space; sized once for the model.
struct RcmState {
  explicit RcmState(const Model& model);

  Vector3 p_rcm_B = Vector3::Zero();            // RCM point on the shaft line
  Vector3 residual_B = Vector3::Zero();         // p_trocar - p_rcm
  double error = 0.0;                           // e_rcm = |residual| (eq. 17, to the line)
  double shaft_fraction = 0.0;                  // 0 at p_pre, 1 at p_post
  double beyond_shaft = 0.0;                    // b, m: the trocar's projection past an end
  double segment_error = 0.0;                   // e_seg, m: the trocar to the shaft segment
  double shaft_length = 0.0;                    // |p_post - p_pre|
  Vector3 shaft_direction_B = Vector3::Zero();  // s = (p_post - p_pre) / |p_post - p_pre|
  Matrix3X J_rcm;                               // 3 x n, d p_rcm / dq

  Matrix6X J_pre, J_post;  // scratch
};

// Requires ForwardKinematics at q. Returns false when the shaft frames
// coincide (|p_s| below kMinShaftLength): the shaft line is then undefined,
// error and segment_error are +inf and J_rcm zero. Otherwise fills `state` and returns true;
// without `with_jacobian`, everything but J_rcm (and its scratch), which is
// left as it was.
inline constexpr double kMinShaftLength = 1e-9;  // m
bool ComputeRcm(const Model& model, const Data& data, const RcmGeometry& rcm, RcmState& state,
                bool with_jacobian = true);
// The same from the shaft's two frame indices and the trocar (a task's
// per-evaluation call, without building an RcmGeometry).
bool ComputeRcm(const Model& model, const Data& data, int pre_frame, int post_frame,
                const Vector3& p_trocar_B, RcmState& state, bool with_jacobian = true);

// Whether the shaft line is defined at q (forward kinematics run here): false
// when the shaft frames' origins coincide there (ComputeRcm). `shaft_length`
// (if not null) gets |p_post - p_pre| at q. Allocates: for input checks at
// set-up, not for a solver's loop.
bool ShaftDefinedAt(const Model& model, const RcmGeometry& rcm, const Eigen::Ref<const VectorX>& q,
                    double* shaft_length = nullptr);

// Orthonormal columns u, v spanning the plane perpendicular to the unit shaft
// direction s, where p_trocar - p_rcm always lies: u is the base axis least
// aligned with s, made orthogonal to it, and v = s x u. The RCM task on (u, v)
// has the two rows that constrain the shaft (the third row of J_rcm, p_rcm
// sliding along the shaft, is no part of the task).
Eigen::Matrix<double, 3, 2> ShaftNormalBasis(const Vector3& s);

}  // namespace rcmik
