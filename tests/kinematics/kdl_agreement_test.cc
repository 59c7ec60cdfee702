// rcmik's forward kinematics and frame Jacobians against orocos-kdl.
//
// The KDL chain is built here, independently of rcmik's loader, from the same
// URDF file: urdfdom parses it, and every URDF joint on the base -> tip path
// becomes one KDL segment whose tip is the joint's child link frame. With
// F = the joint origin in the parent link (URDF <origin>) and a the unit axis
// in the joint frame, the segment is
//   Segment(child, Joint(F.p, F.M * a, RotAxis | TransAxis), F)
// which KDL evaluates as F * motion(a, q), the URDF convention (checked by
// KdlSegmentMatchesUrdfJointConvention below).
//
// KDL's ChainJntToJacSolver gives the Jacobian of the chain tip with reference
// point at the tip origin, expressed in the base, rows [linear; angular]:
// rcmik's convention. Intermediate frames are compared through KDL sub-chains.
#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/model.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

// Both libraries evaluate the same products of transforms in double precision.
constexpr double kAgreementTolerance = 1e-10;
constexpr int kConfigurations = 200;  // random configurations per chain

std::string UrdfPath(const std::string& file) {
  return std::string(RCMIK_DATA_DIR) + "/urdf/" + file;
}

// The largest disagreement over every comparison in this process.
struct Disagreement {
  double fk = 0.0;        // pose entries: metres and rotation-matrix entries
  double jacobian = 0.0;  // Jacobian entries
  std::string fk_where, jacobian_where;
};
Disagreement& Largest() {
  static Disagreement largest;
  return largest;
}
void RecordFk(double error, const std::string& where) {
  if (error > Largest().fk) {
    Largest().fk = error;
    Largest().fk_where = where;
  }
}
void RecordJacobian(double error, const std::string& where) {
  if (error > Largest().jacobian) {
    Largest().jacobian = error;
    Largest().jacobian_where = where;
  }
}

class ReportLargest : public ::testing::Environment {
 public:
  void TearDown() override {
    const Disagreement& d = Largest();
    std::cout << "[kdl_agreement] largest |rcmik - KDL| over all tests run: FK " << d.fk << " ("
              << d.fk_where << "), Jacobian " << d.jacobian << " (" << d.jacobian_where
              << "), tolerance " << kAgreementTolerance << "\n";
  }
};
::testing::Environment* const kReportLargest =
    ::testing::AddGlobalTestEnvironment(new ReportLargest);

// ---- Independent KDL chain from urdfdom ----

struct KdlChain {
  KDL::Chain chain;
  std::vector<std::string> links;  // links[0] = base, links[k] = tip of segment k-1
  std::vector<int> joints_before;  // movable joints in segments 0..k-1, per link
};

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
      throw std::runtime_error("test URDF has an unsupported joint type: " + joint.name);
  }
}

KdlChain BuildKdlChain(const std::string& path, const std::string& base, const std::string& tip) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  if (!urdf) throw std::runtime_error("urdfdom could not parse " + path);
  std::vector<urdf::JointConstSharedPtr> path_joints;  // tip -> base
  for (urdf::LinkConstSharedPtr link = urdf->getLink(tip); link && link->name != base;
       link = link->getParent()) {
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

KDL::Chain SubChain(const KDL::Chain& chain, int num_segments) {
  KDL::Chain sub;
  for (int s = 0; s < num_segments; ++s) sub.addSegment(chain.getSegment(s));
  return sub;
}

Pose ToEigen(const KDL::Frame& f) {
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = f.p[r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = f.M(r, c);
  }
  return X;
}

double PoseDifference(const Pose& a, const Pose& b) {
  return std::max((a.translation() - b.translation()).cwiseAbs().maxCoeff(),
                  (a.linear() - b.linear()).cwiseAbs().maxCoeff());
}

std::string Describe(const std::string& chain, const std::string& link, const VectorX& q) {
  std::ostringstream out;
  out << chain << " " << link << " q = [" << q.transpose() << "]";
  return out.str();
}

// ---- The comparison ----

struct ChainCase {
  std::string name;  // for messages
  std::string file;
  std::string base, tip;
  int num_joints;  // expected
};

void PrintTo(const ChainCase& c, std::ostream* os) { *os << c.name; }

class KdlAgreementTest : public ::testing::TestWithParam<ChainCase> {};

TEST_P(KdlAgreementTest, FramesAndJacobiansAgreeAtRandomConfigurations) {
  const ChainCase& c = GetParam();
  const Model model = Model::FromUrdfFile(UrdfPath(c.file), c.base, c.tip);
  const KdlChain kdl = BuildKdlChain(UrdfPath(c.file), c.base, c.tip);
  const int n = model.num_joints();
  ASSERT_EQ(n, c.num_joints);
  ASSERT_EQ(static_cast<int>(kdl.chain.getNrOfJoints()), n);

  // The same frames and joints, in the same order.
  ASSERT_EQ(model.num_frames(), static_cast<int>(kdl.links.size()));
  for (int f = 0; f < model.num_frames(); ++f) {
    EXPECT_EQ(model.frames()[f].link, kdl.links[f]) << "frame " << f;
  }
  std::vector<std::string> kdl_joint_names;
  for (const KDL::Segment& s : kdl.chain.segments) {
    if (s.getJoint().getType() != KDL::Joint::Fixed)
      kdl_joint_names.push_back(s.getJoint().getName());
  }
  EXPECT_EQ(model.joint_names(), kdl_joint_names);

  // One KDL sub-chain and solvers per frame (frame f = tip of segment f-1).
  std::vector<KDL::Chain> sub_chains(model.num_frames());
  std::vector<std::unique_ptr<KDL::ChainJntToJacSolver>> jac_solvers(model.num_frames());
  for (int f = 1; f < model.num_frames(); ++f) {
    sub_chains[f] = SubChain(kdl.chain, f);
    if (kdl.joints_before[f] > 0) {
      jac_solvers[f] = std::make_unique<KDL::ChainJntToJacSolver>(sub_chains[f]);
    }
  }
  KDL::ChainFkSolverPos_recursive fk_solver(kdl.chain);

  Data data(model);
  Matrix6X J(6, n);
  double largest_fk = 0.0, largest_jacobian = 0.0;
  for (int trial = 0; trial < kConfigurations; ++trial) {
    const VectorX q =
        testing::RandomConfiguration(model.lower_limits(), model.upper_limits(), 1000 + trial);
    ForwardKinematics(model, data, q);
    KDL::JntArray q_kdl(n);
    q_kdl.data = q;
    std::vector<KDL::Frame> kdl_frames(kdl.chain.getNrOfSegments());
    ASSERT_GE(fk_solver.JntToCart(q_kdl, kdl_frames), 0);

    for (int f = 0; f < model.num_frames(); ++f) {
      const std::string where = Describe(c.name, kdl.links[f], q);
      // Forward kinematics of every frame on the chain.
      const Pose X_kdl = f == 0 ? Pose::Identity() : ToEigen(kdl_frames[f - 1]);
      const double fk_error = PoseDifference(data.X_BF[f], X_kdl);
      EXPECT_LE(fk_error, kAgreementTolerance) << where << "\nrcmik X_BF:\n"
                                               << data.X_BF[f].matrix() << "\nKDL:\n"
                                               << X_kdl.matrix();
      largest_fk = std::max(largest_fk, fk_error);
      RecordFk(fk_error, where);

      // The frame Jacobian: KDL's sub-chain Jacobian in the first columns,
      // zero columns for the joints after the frame.
      FrameJacobian(model, data, f, J);
      Matrix6X J_kdl = Matrix6X::Zero(6, n);
      const int m = kdl.joints_before[f];
      if (m > 0) {
        KDL::Jacobian jac(m);
        KDL::JntArray q_sub(m);
        q_sub.data = q.head(m);
        ASSERT_GE(jac_solvers[f]->JntToJac(q_sub, jac), 0);
        J_kdl.leftCols(m) = jac.data;
      }
      const double jacobian_error = (J - J_kdl).cwiseAbs().maxCoeff();
      EXPECT_LE(jacobian_error, kAgreementTolerance) << where << "\nrcmik J:\n"
                                                     << J << "\nKDL J:\n"
                                                     << J_kdl;
      largest_jacobian = std::max(largest_jacobian, jacobian_error);
      RecordJacobian(jacobian_error, where);
    }

    // The joint axes in the base: the angular (revolute) or linear
    // (prismatic) column of the tip Jacobian.
    KDL::Jacobian jac_tip(n);
    ASSERT_GE(jac_solvers.back()->JntToJac(q_kdl, jac_tip), 0);
    for (int j = 0; j < n; ++j) {
      const bool prismatic = model.joints()[j].type == JointType::kPrismatic;
      const Vector3 axis_kdl = prismatic ? Vector3(jac_tip.data.col(j).head<3>())
                                         : Vector3(jac_tip.data.col(j).tail<3>());
      EXPECT_LE((data.axis_B.col(j) - axis_kdl).cwiseAbs().maxCoeff(), kAgreementTolerance)
          << c.name << " joint " << model.joints()[j].name << " rcmik axis_B "
          << data.axis_B.col(j).transpose() << " KDL " << axis_kdl.transpose();
    }
  }
  std::cout << "[kdl_agreement] " << c.name << ": " << kConfigurations
            << " configurations, largest |rcmik - KDL|: FK " << largest_fk << ", Jacobian "
            << largest_jacobian << "\n";
}

INSTANTIATE_TEST_SUITE_P(
    Chains, KdlAgreementTest,
    ::testing::Values(ChainCase{"KC1", "kc1.urdf", "base_link", "link_ee", 9},
                      ChainCase{"KC2", "kc2.urdf", "base_link", "link_ee", 11},
                      ChainCase{"Gen3", "gen3.urdf", "base_link", "end_effector_link", 7},
                      ChainCase{"Mixed", "test_mixed.urdf", "base", "tip", 6},
                      // The robot test set (docs/chains.md).
                      ChainCase{"Ur5eWrist", "ur5e_wrist.urdf", "base_link", "link_ee", 8},
                      ChainCase{"PandaWrist", "panda_wrist.urdf", "base_link", "link_ee", 9},
                      ChainCase{"IiwaInsertion", "iiwa_insertion.urdf", "base_link", "link_ee", 12},
                      ChainCase{"Xarm7Wrist3", "xarm7_wrist3.urdf", "base_link", "link_ee", 10},
                      // Base below the URDF root and below a movable joint.
                      ChainCase{"MixedFromL1", "test_mixed.urdf", "l1", "l5", 4},
                      // From the URDF root, ending at a fixed-joint link.
                      ChainCase{"MixedFromWorld", "test_mixed.urdf", "world", "l3_offset", 3}),
    [](const ::testing::TestParamInfo<ChainCase>& param_info) { return param_info.param.name; });

// The KDL construction above reproduces the URDF convention
// X_PC = F * Rot(a, q) (revolute) or F * Trans(a q) (prismatic), with a the
// unit axis in the joint frame, written out here by hand.
TEST(KdlReferenceTest, KdlSegmentMatchesUrdfJointConvention) {
  urdf::Joint joint;
  joint.name = "j";
  joint.child_link_name = "c";
  joint.parent_to_joint_origin_transform.position = urdf::Vector3(0.1, -0.2, 0.3);
  joint.parent_to_joint_origin_transform.rotation.setFromRPY(0.3, -0.2, 1.1);
  joint.axis = urdf::Vector3(0.0, 2.0, 1.0);  // not unit
  const double q = 0.7;
  const Vector3 a = Vector3(0.0, 2.0, 1.0).normalized();
  Pose F = Pose::Identity();
  F.translation() = Vector3(0.1, -0.2, 0.3);
  F.linear() =
      (Eigen::AngleAxisd(1.1, Vector3::UnitZ()) * Eigen::AngleAxisd(-0.2, Vector3::UnitY()) *
       Eigen::AngleAxisd(0.3, Vector3::UnitX()))
          .toRotationMatrix();

  for (const auto type : {urdf::Joint::REVOLUTE, urdf::Joint::PRISMATIC}) {
    joint.type = type;
    const KDL::Segment segment = ToKdlSegment(joint);
    Pose motion = Pose::Identity();
    if (type == urdf::Joint::REVOLUTE) {
      motion.linear() = Eigen::AngleAxisd(q, a).toRotationMatrix();
    } else {
      motion.translation() = q * a;
    }
    const Pose expected = F * motion;
    const Pose actual = ToEigen(segment.pose(q));
    EXPECT_LE(PoseDifference(actual, expected), kAgreementTolerance)
        << "type " << type << "\nKDL:\n"
        << actual.matrix() << "\nexpected:\n"
        << expected.matrix();
  }
}

}  // namespace
}  // namespace rcmik
