// Synthetic hyper-redundant chains of any length for the scaling benchmarks
// (issue 14 item 4, docs/scaling.md): the Kinova Gen3 arm and the tool shaft
// of KC-1 (data/urdf/kc1.urdf up to interface_link) carrying a generated tool
// of k = n - 7 revolute joints, alternately pitch (about the link's x axis)
// and yaw (y), kSyntheticLinkLength apart along the tool axis, limits
// +-kSyntheticJointLimit. The tool is a second branch of kc1.urdf from
// interface_link (KC-1's own wrist stays in the file, off the chain
// base_link -> tool_tip).
#pragma once

#include <string>
#include <vector>

#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/rcm.h"

namespace rcmik::testing {

inline constexpr int kSyntheticArmJoints = 7;
inline constexpr double kSyntheticShaftLength = 0.28;  // m, interface_link -> joint 1 (KC-1's)
inline constexpr double kSyntheticLinkLength = 0.008;  // m, KC-2's pitch_link spacing
inline constexpr double kSyntheticTipOffset = 0.015;   // m, last joint -> tool_tip (KC's link_ee)
inline constexpr double kSyntheticJointLimit = 0.7853981633974483;  // rad, pi/4
inline constexpr double kSyntheticJointVelocity = 5.2;              // rad/s, KC's tool joints
// The trocar sits on the shaft at q_ref, this fraction of the way from p_pre to p_post.
inline constexpr double kSyntheticTrocarFraction = 0.6;
// The tip path: a helix (paper eq. 22) from the tip at q_ref, radius
// kSyntheticHelixRadius (the authors' launch files' 0.015 m), 0.01 m rise per
// turn, kSyntheticPointsPerTurn points per turn, the orientation at q_ref.
inline constexpr double kSyntheticHelixRadius = 0.015;  // m
inline constexpr int kSyntheticPointsPerTurn = 25;
// The chain sizes of the benchmarks (joints n = 7 + k).
inline constexpr int kSyntheticSizes[] = {9, 11, 14, 18, 23, 30, 40};

struct SyntheticChain {
  std::string urdf;  // the generated URDF (XML)
  std::string base, tip, shaft_from, shaft_to;
  Model model;
  RcmGeometry rcm;  // pre interface_link, post tool_link_1, trocar on the shaft at q_ref
  VectorX q_ref;  // KC's q0 on the arm, the tool bent by 0.4 rad (pitch) and 0.2 rad (yaw) in total
  std::vector<Pose> path;  // path[0] = FK(q_ref) of the tip; path_points points
};

// The URDF of kc1.urdf (read from kc1_urdf_path) with the generated tool of
// num_joints - 7 joints. Throws std::invalid_argument if num_joints < 9.
std::string SyntheticChainUrdf(const std::string& kc1_urdf_path, int num_joints);

// The chain, its RCM and its path. Checks what the benchmarks rely on and
// throws std::runtime_error saying which failed: n joints, q_ref within the
// limits, RCM error at q_ref below 1e-12 m, m(q_ref) > 1e-3 (away from a
// singularity), path[0] = FK(q_ref).
SyntheticChain MakeSyntheticChain(const std::string& kc1_urdf_path, int num_joints,
                                  int path_points = kSyntheticPointsPerTurn);

}  // namespace rcmik::testing
