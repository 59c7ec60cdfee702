#include "tests/support/kdl_chain.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <stdexcept>

namespace rcmik::testing {

KDL::Frame ToKdl(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w),
                    KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

KDL::Segment ToKdlSegment(const urdf::Joint& joint) {
  const KDL::Frame F = ToKdl(joint.parent_to_joint_origin_transform);
  KDL::Vector axis(joint.axis.x, joint.axis.y, joint.axis.z);
  switch (joint.type) {
    case urdf::Joint::FIXED:
      return KDL::Segment(joint.child_link_name, KDL::Joint(joint.name, KDL::Joint::Fixed), F);
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      axis.Normalize();
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, F.p, F.M * axis, KDL::Joint::RotAxis), F);
    case urdf::Joint::PRISMATIC:
      axis.Normalize();
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, F.p, F.M * axis, KDL::Joint::TransAxis), F);
    default:
      throw std::runtime_error("KDL reference chain: unsupported joint type: " + joint.name);
  }
}

KdlChain BuildKdlChain(const urdf::ModelInterface& urdf, const std::string& base,
                       const std::string& tip) {
  std::vector<urdf::JointConstSharedPtr> path_joints;  // tip -> base
  urdf::LinkConstSharedPtr link = urdf.getLink(tip);
  if (!link) throw std::runtime_error("KDL reference chain: no link " + tip);
  for (; link && link->name != base; link = link->getParent()) {
    if (!link->parent_joint) throw std::runtime_error(tip + " is not below " + base);
    path_joints.push_back(link->parent_joint);
  }
  std::reverse(path_joints.begin(), path_joints.end());
  KdlChain out;
  out.links.push_back(base);
  out.joints_before.push_back(0);
  for (const auto& joint : path_joints) {
    out.chain.addSegment(ToKdlSegment(*joint));
    out.links.push_back(joint->child_link_name);
    out.joints_before.push_back(static_cast<int>(out.chain.getNrOfJoints()));
  }
  return out;
}

KdlChain KdlChainFromUrdfFile(const std::string& path, const std::string& base,
                              const std::string& tip) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  if (!urdf) throw std::runtime_error("urdfdom could not parse " + path);
  return BuildKdlChain(*urdf, base, tip);
}

KdlChain KdlChainFromUrdfString(const std::string& xml, const std::string& base,
                                const std::string& tip) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) throw std::runtime_error("urdfdom could not parse the URDF string");
  return BuildKdlChain(*urdf, base, tip);
}

}  // namespace rcmik::testing
