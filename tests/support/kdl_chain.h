// An orocos-kdl chain built from a URDF with urdfdom, independently of
// rcmik's own loader: the reference kinematics of tests/kinematics/kdl_agreement_test.cc
// and the KDL side of bench/kinematics_benchmark.cc.
//
// Every URDF joint on the base -> tip path becomes one KDL segment whose tip
// is the joint's child link frame. With F = the joint origin in the parent
// link (URDF <origin>) and a the unit axis in the joint frame, the segment is
//   Segment(child, Joint(F.p, F.M * a, RotAxis | TransAxis), F)
// which KDL evaluates as F * motion(a, q), the URDF convention.
//
// KDL's ChainJntToJacSolver gives the Jacobian of the chain tip with reference
// point at the tip origin, expressed in the base, rows [linear; angular]:
// rcmik's convention (rcmik/kinematics/types.h).
#pragma once

#include <urdf_model/joint.h>
#include <urdf_model/model.h>

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <string>
#include <vector>

namespace rcmik::testing {

struct KdlChain {
  KDL::Chain chain;
  std::vector<std::string> links;  // links[0] = base, links[k] = tip of segment k-1
  std::vector<int> joints_before;  // movable joints in segments 0..k-1, per link
};

KDL::Frame ToKdl(const urdf::Pose& pose);

// One segment per URDF joint (fixed, revolute, continuous, prismatic);
// throws std::runtime_error naming the joint for any other type.
KDL::Segment ToKdlSegment(const urdf::Joint& joint);

// The chain base -> tip; throws std::runtime_error if the URDF does not parse
// or tip is not below base.
KdlChain BuildKdlChain(const urdf::ModelInterface& urdf, const std::string& base,
                       const std::string& tip);
KdlChain KdlChainFromUrdfFile(const std::string& path, const std::string& base,
                              const std::string& tip);
KdlChain KdlChainFromUrdfString(const std::string& xml, const std::string& base,
                                const std::string& tip);

}  // namespace rcmik::testing
