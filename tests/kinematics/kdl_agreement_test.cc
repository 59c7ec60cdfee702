// rcmik's forward kinematics and frame Jacobians against orocos-kdl.
//
// The KDL chain is built independently of rcmik's loader, from the same URDF:
// urdfdom parses it and tests/support/kdl_chain.h turns every joint on the
// base -> tip path into one KDL segment (the URDF convention, checked by
// KdlSegmentMatchesUrdfJointConvention below). KDL's ChainJntToJacSolver
// gives the tip Jacobian in rcmik's convention; intermediate frames are
// compared through KDL sub-chains. The chains: the URDF files of data/urdf
// and the synthetic 9-40 joint chains of tests/support/synthetic_chain.h.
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
#include "tests/support/kdl_chain.h"
#include "tests/support/synthetic_chain.h"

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

// ---- The independent KDL chain (tests/support/kdl_chain.h) ----

using testing::KdlChain;
using testing::ToKdlSegment;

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
  std::string file;  // in data/urdf; empty: the synthetic chain of num_joints joints
  std::string base, tip;
  int num_joints;  // expected
};

// rcmik's model and the KDL chain of one case, from the same URDF text.
struct Chains {
  Model model;
  KdlChain kdl;
};
Chains Load(const ChainCase& c) {
  if (c.file.empty()) {
    testing::SyntheticChain s = testing::MakeSyntheticChain(UrdfPath("kc1.urdf"), c.num_joints);
    KdlChain kdl = testing::KdlChainFromUrdfString(s.urdf, c.base, c.tip);
    return {std::move(s.model), std::move(kdl)};
  }
  return {Model::FromUrdfFile(UrdfPath(c.file), c.base, c.tip),
          testing::KdlChainFromUrdfFile(UrdfPath(c.file), c.base, c.tip)};
}

void PrintTo(const ChainCase& c, std::ostream* os) { *os << c.name; }

class KdlAgreementTest : public ::testing::TestWithParam<ChainCase> {};

TEST_P(KdlAgreementTest, FramesAndJacobiansAgreeAtRandomConfigurations) {
  const ChainCase& c = GetParam();
  const Chains chains = Load(c);
  const Model& model = chains.model;
  const KdlChain& kdl = chains.kdl;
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
                      ChainCase{"MixedFromWorld", "test_mixed.urdf", "world", "l3_offset", 3},
                      // The synthetic chains of the scaling benchmarks (KC-1's
                      // arm and a generated tool; sizes from kSyntheticSizes).
                      ChainCase{"Synthetic9", "", "base_link", "tool_tip", 9},
                      ChainCase{"Synthetic23", "", "base_link", "tool_tip", 23},
                      ChainCase{"Synthetic40", "", "base_link", "tool_tip", 40}),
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

// The generated chains the scaling benchmarks rely on, checked with KDL's
// FK: every size builds (MakeSyntheticChain's own checks pass), the trocar
// lies on KDL's shaft line at q_ref, path[0] is KDL's tip pose at q_ref and
// the path is the helix of its radius; too short a tool is refused.
TEST(SyntheticChainTest, EverySizeIsValidAndItsTargetsComeFromFk) {
  for (const int n : testing::kSyntheticSizes) {
    const testing::SyntheticChain s = testing::MakeSyntheticChain(UrdfPath("kc1.urdf"), n);
    ASSERT_EQ(s.model.num_joints(), n);
    const KdlChain kdl = testing::KdlChainFromUrdfString(s.urdf, s.base, s.tip);
    ASSERT_EQ(static_cast<int>(kdl.chain.getNrOfJoints()), n);
    KDL::ChainFkSolverPos_recursive fk(kdl.chain);
    KDL::JntArray q(n);
    q.data = s.q_ref;
    std::vector<KDL::Frame> frames(kdl.chain.getNrOfSegments());
    ASSERT_GE(fk.JntToCart(q, frames), 0);
    const auto at = [&](const std::string& link) {
      const auto it = std::find(kdl.links.begin(), kdl.links.end(), link);
      EXPECT_NE(it, kdl.links.end()) << link;
      const int f = static_cast<int>(it - kdl.links.begin());
      return f == 0 ? Pose::Identity() : ToEigen(frames[f - 1]);
    };
    const Vector3 p_pre = at(s.shaft_from).translation(), p_post = at(s.shaft_to).translation();
    const Vector3 s_hat = (p_post - p_pre).normalized();
    const Vector3 r = s.rcm.p_trocar_B - p_pre;
    EXPECT_LE((r - s_hat.dot(r) * s_hat).norm(), 1e-12) << "n = " << n << ": trocar off the shaft";
    EXPECT_NEAR((p_post - p_pre).norm(), testing::kSyntheticShaftLength, 1e-12) << "n = " << n;
    EXPECT_LE(PoseDifference(s.path.front(), at(s.tip)), kAgreementTolerance) << "n = " << n;
    // Every point on the circle of the helix's radius about p0 - (radius, 0), orientation fixed.
    const Vector3 centre =
        s.path.front().translation() - Vector3(testing::kSyntheticHelixRadius, 0.0, 0.0);
    for (const Pose& X : s.path) {
      const Vector3 d = X.translation() - centre;
      EXPECT_NEAR(std::hypot(d.x(), d.y()), testing::kSyntheticHelixRadius, 1e-12) << "n = " << n;
      EXPECT_EQ(X.linear(), s.path.front().linear()) << "n = " << n;
    }
    EXPECT_GT((s.path.back().translation() - s.path.front().translation()).norm(), 0.01);
  }
  EXPECT_THROW(testing::SyntheticChainUrdf(UrdfPath("kc1.urdf"), 8), std::invalid_argument);
}

}  // namespace
}  // namespace rcmik
