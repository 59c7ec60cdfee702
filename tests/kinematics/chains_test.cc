// The facts of docs/chains.md, checked on data/urdf/kc1.urdf, kc2.urdf and
// gen3.urdf: joint counts, link_ee at q0 near the path centre, the shaft's
// distance from the trocar at q0, positive manipulability at q0.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/rcm.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

constexpr double kPathCentreTolerance = 1e-3;   // m: "within 1 mm of the path centre"
constexpr double kTrocarGapTolerance = 2e-5;    // m: +-0.02 mm on the stated gap
constexpr double kShaftLength = 0.28;           // m, interface_link -> first tool joint
constexpr double kShaftLengthTolerance = 1e-6;  // m (KC-2's pitch axis is offset 0.16 mm)
constexpr double kSameArmTolerance = 1e-12;     // m and rotation entries
const Vector3 kTrocar(0.406, -0.024, 0.415);    // in base_link

std::string UrdfPath(const std::string& file) {
  return std::string(RCMIK_DATA_DIR) + "/urdf/" + file;
}

VectorX ArmQ0() {
  VectorX q(7);
  q << 0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0;
  return q;
}

struct ChainFacts {
  std::string name;
  std::string file;
  int num_joints;
  std::string post_link;  // first tool joint's link (p_post)
  Vector3 path_centre;
  double trocar_gap;  // m, shaft to trocar at q0
  std::vector<std::string> joint_names;
};

void PrintTo(const ChainFacts& c, std::ostream* os) { *os << c.name; }

ChainFacts Kc1() {
  return {"KC1",
          "kc1.urdf",
          9,
          "pitch_link",
          Vector3(0.468, -0.024, 0.279),
          0.11e-3,
          {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_7",
           "joint_pitch", "joint_yaw"}};
}

ChainFacts Kc2() {
  return {"KC2",
          "kc2.urdf",
          11,
          "pitch_link_1",
          Vector3(0.476, -0.025, 0.264),
          1.25e-3,
          {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_7",
           "joint_pitch_1", "joint_pitch_2", "joint_pitch_3", "joint_yaw"}};
}

// q0: the arm's q0 followed by zeros for the tool joints.
VectorX Q0(int num_joints) {
  VectorX q = VectorX::Zero(num_joints);
  q.head(7) = ArmQ0();
  return q;
}

class ChainFactsTest : public ::testing::TestWithParam<ChainFacts> {
 protected:
  ChainFactsTest()
      : model_(Model::FromUrdfFile(UrdfPath(GetParam().file), "base_link", "link_ee")),
        data_(model_) {}
  Model model_;
  Data data_;
};

TEST_P(ChainFactsTest, JointCountAndNames) {
  EXPECT_EQ(model_.num_joints(), GetParam().num_joints);
  EXPECT_EQ(model_.joint_names(), GetParam().joint_names);
}

TEST_P(ChainFactsTest, LinkEeAtQ0IsNearThePathCentre) {
  ForwardKinematics(model_, data_, Q0(model_.num_joints()));
  const Vector3 p_ee = data_.X_BF[model_.tip_frame()].translation();
  EXPECT_LE((p_ee - GetParam().path_centre).norm(), kPathCentreTolerance)
      << GetParam().name << " link_ee at q0 " << p_ee.transpose() << ", path centre "
      << GetParam().path_centre.transpose();
  std::cout << "[chains] " << GetParam().name << " link_ee at q0 " << p_ee.transpose() << ", "
            << (p_ee - GetParam().path_centre).norm() * 1e3 << " mm from the path centre\n";
}

TEST_P(ChainFactsTest, ShaftPassesTheTrocarAtTheStatedGap) {
  const RcmGeometry rcm =
      RcmGeometry::FromLinks(model_, "interface_link", GetParam().post_link, kTrocar);
  EXPECT_EQ(rcm.pre_frame, model_.FrameIndex("interface_link"));
  EXPECT_EQ(rcm.post_frame, model_.FrameIndex(GetParam().post_link));
  ForwardKinematics(model_, data_, Q0(model_.num_joints()));
  RcmState state(model_);
  ASSERT_TRUE(ComputeRcm(model_, data_, rcm, state));
  EXPECT_NEAR(state.error, GetParam().trocar_gap, kTrocarGapTolerance)
      << GetParam().name << " e_rcm at q0 = " << state.error * 1e3 << " mm, stated "
      << GetParam().trocar_gap * 1e3 << " mm";
  std::cout << "[chains] " << GetParam().name << " e_rcm at q0 " << state.error * 1e3
            << " mm, shaft fraction " << state.shaft_fraction << ", shaft length "
            << state.shaft_length << " m\n";
  EXPECT_NEAR(state.shaft_length, kShaftLength, kShaftLengthTolerance);
  // The trocar is between the interface and the first tool joint.
  EXPECT_GT(state.shaft_fraction, 0.0);
  EXPECT_LT(state.shaft_fraction, 1.0);
  // p_rcm is on the shaft line and e_rcm its distance to the trocar.
  const Vector3 p_pre = data_.X_BF[rcm.pre_frame].translation();
  const Vector3 p_post = data_.X_BF[rcm.post_frame].translation();
  const Vector3 expected_rcm = p_pre + state.shaft_fraction * (p_post - p_pre);
  EXPECT_LE((state.p_rcm_B - expected_rcm).norm(), kSameArmTolerance)
      << state.p_rcm_B.transpose() << " vs " << expected_rcm.transpose();
  EXPECT_NEAR((kTrocar - state.p_rcm_B).norm(), state.error, kSameArmTolerance);
}

TEST_P(ChainFactsTest, ManipulabilityAtQ0IsPositive) {
  ForwardKinematics(model_, data_, Q0(model_.num_joints()));
  Matrix6X J(6, model_.num_joints());
  FrameJacobian(model_, data_, model_.tip_frame(), J);
  const double m = Manipulability(J);
  EXPECT_GT(m, 0.0) << GetParam().name;
  EXPECT_GT(Manipulability(J, ManipulabilityKind::kTranslational), 0.0) << GetParam().name;
  std::cout << "[chains] " << GetParam().name << " manipulability at q0: " << m << "\n";
}

INSTANTIATE_TEST_SUITE_P(Chains, ChainFactsTest, ::testing::Values(Kc1(), Kc2()),
                         [](const ::testing::TestParamInfo<ChainFacts>& param_info) {
                           return param_info.param.name;
                         });

// gen3.urdf, kc1.urdf and kc2.urdf share the same arm: bracelet_link agrees at
// random arm configurations, and gen3's end_effector_link is forceps_base_link.
TEST(ChainsTest, Gen3ArmIsTheArmOfBothChains) {
  const Model gen3 = Model::FromUrdfFile(UrdfPath("gen3.urdf"), "base_link", "end_effector_link");
  ASSERT_EQ(gen3.num_joints(), 7);
  EXPECT_EQ(gen3.joint_names(),
            (std::vector<std::string>{"joint_1", "joint_2", "joint_3", "joint_4", "joint_5",
                                      "joint_6", "joint_7"}));
  Data gen3_data(gen3);
  for (const ChainFacts& chain : {Kc1(), Kc2()}) {
    const Model model = Model::FromUrdfFile(UrdfPath(chain.file), "base_link", "link_ee");
    Data data(model);
    EXPECT_EQ(model.lower_limits().head(7), gen3.lower_limits()) << chain.name;
    EXPECT_EQ(model.upper_limits().head(7), gen3.upper_limits()) << chain.name;
    EXPECT_EQ(model.velocity_limits().head(7), gen3.velocity_limits()) << chain.name;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      const VectorX q =
          testing::RandomConfiguration(model.lower_limits(), model.upper_limits(), seed);
      ForwardKinematics(model, data, q);
      ForwardKinematics(gen3, gen3_data, q.head(7));
      for (const auto& [arm_link, chain_link] :
           {std::pair<std::string, std::string>{"bracelet_link", "bracelet_link"},
            {"end_effector_link", "forceps_base_link"}}) {
        const Pose& a = gen3_data.X_BF[gen3.FrameIndex(arm_link)];
        const Pose& b = data.X_BF[model.FrameIndex(chain_link)];
        EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), kSameArmTolerance)
            << chain.name << " " << chain_link << " at seed " << seed << "\ngen3:\n"
            << a.matrix() << "\n"
            << chain.name << ":\n"
            << b.matrix();
      }
    }
  }
}

}  // namespace
}  // namespace rcmik
