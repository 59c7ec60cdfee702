// The robot test set of docs/chains.md (issue 10): UR5e, Franka Emika Panda,
// KUKA LBR iiwa 14 R820 and UFACTORY xArm 7 arms with wristed tools.
// Checked on each URDF: the joint count, names, types and limits; the arm's
// flange pose against the manufacturer's DH table, evaluated here directly
// (an independent check of the URDF transcription, at q0 and at random
// configurations); and the facts of each scenario pair: link_ee at q0 is the
// path centre, its rotation the path orientation, and the trocar is on the
// shaft at q0 between 40 and 60 % of the way along a 0.2-0.3 m shaft.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/scenario.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kDhTolerance = 1e-12;          // m and rotation entries
constexpr double kPathCentreTolerance = 1e-5;   // m: the centre is link_ee at q0, rounded to 1 um
constexpr double kOrientationTolerance = 1e-9;  // rotation entries: rounded to 12 digits
constexpr double kTrocarGapMax = 1e-4;          // m: the trocar is on the shaft at q0
constexpr int kRandomConfigurations = 50;

std::string DataPath(const std::string& file) { return std::string(RCMIK_DATA_DIR) + "/" + file; }

// One row of a DH table (the joint angle is added to theta).
struct DhRow {
  double a, d, alpha;
};

enum class DhConvention {
  kStandard,  // A_i = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)
  kModified,  // Craig: A_i = Rot_x(alpha_{i-1}) Trans_x(a_{i-1}) Rot_z(theta_i) Trans_z(d_i),
              // the row i holding (a_{i-1}, d_i, alpha_{i-1})
};

Pose RotZ(double t) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(t, Vector3::UnitZ()).toRotationMatrix();
  return X;
}
Pose RotX(double t) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(t, Vector3::UnitX()).toRotationMatrix();
  return X;
}
Pose Trans(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(x, y, z);
  return X;
}

// The flange pose from the published table: the product of the rows, then
// `flange_d` along the last z axis.
Pose DhFlange(const std::vector<DhRow>& table, DhConvention convention, double flange_d,
              const VectorX& q) {
  Pose X = Pose::Identity();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const DhRow& r = table[i];
    const double theta = q[static_cast<int>(i)];
    if (convention == DhConvention::kStandard) {
      X = X * RotZ(theta) * Trans(0, 0, r.d) * Trans(r.a, 0, 0) * RotX(r.alpha);
    } else {
      X = X * RotX(r.alpha) * Trans(r.a, 0, 0) * RotZ(theta) * Trans(0, 0, r.d);
    }
  }
  return X * Trans(0, 0, flange_d);
}

double PoseDifference(const Pose& a, const Pose& b) {
  return std::max((a.translation() - b.translation()).cwiseAbs().maxCoeff(),
                  (a.linear() - b.linear()).cwiseAbs().maxCoeff());
}

struct RobotSetChain {
  std::string name;  // the URDF and scenario stem
  std::vector<std::string> joint_names;
  int num_prismatic;
  std::string flange;      // link that is the arm's DH flange frame
  std::string shaft_post;  // first tool joint's link (p_post)
  std::vector<DhRow> dh;   // the arm's published table
  DhConvention convention;
  double flange_d;                   // m, last z offset to the flange
  std::vector<double> arm_velocity;  // rad/s, datasheet
};

void PrintTo(const RobotSetChain& c, std::ostream* os) { *os << c.name; }

const double kH = kPi / 2;

RobotSetChain Ur5e() {
  // Universal Robots, "DH parameters for calculations of kinematics and
  // dynamics" (UR5e); UR5e datasheet: 180 deg/s on every joint.
  return {"ur5e_wrist",
          {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_pitch",
           "joint_yaw"},
          0,
          "flange_link",
          "pitch_link",
          {{0, 0.1625, kH},
           {-0.425, 0, 0},
           {-0.3922, 0, 0},
           {0, 0.1333, kH},
           {0, 0.0997, -kH},
           {0, 0.0996, 0}},
          DhConvention::kStandard,
          0.0,
          std::vector<double>(6, kPi)};
}

RobotSetChain Panda() {
  // Franka Emika, "Robot and interface specifications" (Craig convention),
  // flange d = 0.107; velocity limits 2.175 (joints 1-4) and 2.61 rad/s.
  return {"panda_wrist",
          {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_7",
           "joint_pitch", "joint_yaw"},
          0,
          "flange_link",
          "pitch_link",
          {{0, 0.333, 0},
           {0, 0, -kH},
           {0, 0.316, kH},
           {0.0825, 0, kH},
           {-0.0825, 0.384, -kH},
           {0, 0, kH},
           {0.088, 0, kH}},
          DhConvention::kModified,
          0.107,
          {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61}};
}

double Deg(double d) { return d * kPi / 180.0; }

RobotSetChain Iiwa() {
  // KUKA LBR iiwa 14 R820 specification: 0.36 / 0.42 / 0.40 / 0.126 m,
  // 85, 85, 100, 75, 130, 135, 135 deg/s.
  return {"iiwa_insertion",
          {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_7",
           "joint_insertion", "joint_roll", "joint_pitch_1", "joint_yaw", "joint_pitch_2"},
          1,
          "flange_link",
          "roll_link",
          {{0, 0.36, -kH},
           {0, 0, kH},
           {0, 0.42, kH},
           {0, 0, -kH},
           {0, 0.4, -kH},
           {0, 0, kH},
           {0, 0.126, 0}},
          DhConvention::kStandard,
          0.0,
          {Deg(85), Deg(85), Deg(100), Deg(75), Deg(130), Deg(135), Deg(135)}};
}

RobotSetChain Xarm7() {
  // UFACTORY, "Kinematic and Dynamic Parameters of UFACTORY xArm Series"
  // (xArm 7, modified D-H); link_7 is the flange; 180 deg/s.
  return {"xarm7_wrist3",
          {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_7",
           "joint_pitch", "joint_yaw", "joint_roll"},
          0,
          "link_7",
          "pitch_link",
          {{0, 0.267, 0},
           {0, 0, -kH},
           {0, 0.293, kH},
           {0.0525, 0, kH},
           {0.0775, 0.3425, kH},
           {0, 0, kH},
           {0.076, 0.097, -kH}},
          DhConvention::kModified,
          0.0,
          std::vector<double>(7, kPi)};
}

class RobotSetChainTest : public ::testing::TestWithParam<RobotSetChain> {
 protected:
  RobotSetChainTest()
      : model_(Model::FromUrdfFile(DataPath("urdf/" + GetParam().name + ".urdf"), "base_link",
                                   "link_ee")),
        data_(model_) {}
  Model model_;
  Data data_;
};

TEST_P(RobotSetChainTest, JointNamesTypesAndLimits) {
  const RobotSetChain& c = GetParam();
  ASSERT_EQ(model_.num_joints(), static_cast<int>(c.joint_names.size())) << c.name;
  EXPECT_EQ(model_.joint_names(), c.joint_names) << c.name;
  int prismatic = 0;
  const int arm_joints = static_cast<int>(c.dh.size());
  for (int j = 0; j < model_.num_joints(); ++j) {
    const Joint& joint = model_.joints()[j];
    if (joint.type == JointType::kPrismatic) {
      ++prismatic;
      EXPECT_EQ(joint.lower, 0.0) << c.name << " " << joint.name;
      EXPECT_EQ(joint.upper, 0.15) << c.name << " " << joint.name;
      EXPECT_EQ(joint.max_velocity, 0.1) << c.name << " " << joint.name;
      continue;
    }
    EXPECT_EQ(joint.type, JointType::kRevolute) << c.name << " " << joint.name;
    EXPECT_LT(joint.lower, joint.upper) << c.name << " " << joint.name;
    if (j < arm_joints) {
      EXPECT_NEAR(joint.max_velocity, c.arm_velocity[j], 1e-12) << c.name << " " << joint.name;
    } else {
      // Tool joints: +-pi/2, 5.2 rad/s, as KC-1's.
      EXPECT_EQ(joint.lower, -kH) << c.name << " " << joint.name;
      EXPECT_EQ(joint.upper, kH) << c.name << " " << joint.name;
      EXPECT_EQ(joint.max_velocity, 5.2) << c.name << " " << joint.name;
    }
  }
  EXPECT_EQ(prismatic, c.num_prismatic) << c.name;
}

TEST_P(RobotSetChainTest, FlangeMatchesThePublishedDhTable) {
  const RobotSetChain& c = GetParam();
  const Scenario scenario = LoadScenario(DataPath("scenarios/" + c.name + "_helix_rcm.yaml"));
  const int flange = model_.FrameIndex(c.flange);
  const int arm_joints = static_cast<int>(c.dh.size());
  double largest = 0.0;
  for (int trial = -1; trial < kRandomConfigurations; ++trial) {
    const VectorX q = trial < 0 ? scenario.q0
                                : testing::RandomConfiguration(model_.lower_limits(),
                                                               model_.upper_limits(), 500 + trial);
    ForwardKinematics(model_, data_, q);
    const Pose expected = DhFlange(c.dh, c.convention, c.flange_d, q.head(arm_joints));
    const double difference = PoseDifference(data_.X_BF[flange], expected);
    EXPECT_LE(difference, kDhTolerance) << c.name << " q = [" << q.transpose() << "]\nrcmik:\n"
                                        << data_.X_BF[flange].matrix() << "\nDH table:\n"
                                        << expected.matrix();
    largest = std::max(largest, difference);
  }
  std::cout << "[robot_set] " << c.name << " flange vs DH table, largest difference " << largest
            << "\n";
}

TEST_P(RobotSetChainTest, ScenariosStartOnThePathWithTheTrocarOnTheShaft) {
  const RobotSetChain& c = GetParam();
  for (const std::string kind : {"helix_rcm", "lissajous"}) {
    const std::string file = c.name + "_" + kind + ".yaml";
    const Scenario scenario = LoadScenario(DataPath("scenarios/" + file));
    EXPECT_EQ(scenario.start, StartMode::kQ0) << file;
    ASSERT_EQ(scenario.q0.size(), model_.num_joints()) << file;
    EXPECT_EQ(scenario.rcm.has_value(), kind == "helix_rcm") << file;
    ForwardKinematics(model_, data_, scenario.q0);
    const Pose& X_ee = data_.X_BF[model_.tip_frame()];
    EXPECT_LE((X_ee.translation() - scenario.path.center).norm(), kPathCentreTolerance)
        << file << ": link_ee at q0 " << X_ee.translation().transpose() << ", centre "
        << scenario.path.center.transpose();
    EXPECT_LE((X_ee.linear() - scenario.path.orientation).cwiseAbs().maxCoeff(),
              kOrientationTolerance)
        << file << ": link_ee rotation at q0\n"
        << X_ee.linear() << "\npath orientation\n"
        << scenario.path.orientation;
    // Away from singularities: the tip Jacobian has full rank at q0.
    Matrix6X J(6, model_.num_joints());
    FrameJacobian(model_, data_, model_.tip_frame(), J);
    EXPECT_GT(Manipulability(J), 0.1) << file;
    if (!scenario.rcm) continue;
    EXPECT_EQ(scenario.rcm->shaft_from, "interface_link") << file;
    EXPECT_EQ(scenario.rcm->shaft_to, c.shaft_post) << file;
    const RcmGeometry rcm = RcmGeometry::FromLinks(model_, scenario.rcm->shaft_from,
                                                   scenario.rcm->shaft_to, scenario.rcm->trocar);
    RcmState state(model_);
    ASSERT_TRUE(ComputeRcm(model_, data_, rcm, state)) << file;
    EXPECT_LE(state.error, kTrocarGapMax) << file;
    EXPECT_GE(state.shaft_fraction, 0.4) << file;
    EXPECT_LE(state.shaft_fraction, 0.6) << file;
    EXPECT_GE(state.shaft_length, 0.2) << file;
    EXPECT_LE(state.shaft_length, 0.3) << file;
    std::cout << "[robot_set] " << file << ": e_rcm at q0 " << state.error * 1e3
              << " mm, shaft fraction " << state.shaft_fraction << ", shaft " << state.shaft_length
              << " m, m(q0) " << Manipulability(J) << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(RobotSet, RobotSetChainTest,
                         ::testing::Values(Ur5e(), Panda(), Iiwa(), Xarm7()),
                         [](const ::testing::TestParamInfo<RobotSetChain>& p) {
                           return p.param.name;
                         });

}  // namespace
}  // namespace rcmik
