// Model loading: every URDF error is an InputError naming the file and the
// offending link or joint; a loaded chain has the joints, limits and frames
// of the file (data/urdf/kc1.urdf and data/urdf/test_mixed.urdf).
#include "rcmik/kinematics/model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "tests/support/input_error_message.h"

namespace rcmik {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Values read from the URDF text are reproduced exactly or to a few ulps.
constexpr double kExactTolerance = 1e-14;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr char kSource[] = "unit_test.urdf";

std::string UrdfPath(const std::string& file) {
  return std::string(RCMIK_DATA_DIR) + "/urdf/" + file;
}

std::string FromStringError(const std::string& xml, const std::string& base = "base",
                            const std::string& tip = "tip") {
  return InputErrorMessage([&] { Model::FromUrdfString(xml, base, tip, kSource); });
}

// base -(fixed j_fixed)-> mid -(`joint`, named by the caller)-> tip
std::string UrdfWithJoint(const std::string& joint) {
  return R"(<robot name="r">
  <link name="base"/><link name="mid"/><link name="tip"/>
  <joint name="j_fixed" type="fixed"><parent link="base"/><child link="mid"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/></joint>
  )" + joint +
         R"(
</robot>)";
}

std::string RevoluteJoint(const std::string& name, const std::string& axis,
                          const std::string& origin_xyz = "0 0 0.1",
                          const std::string& lower = "-1", const std::string& upper = "1") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"mid\"/>" +
         "<child link=\"tip\"/><origin xyz=\"" + origin_xyz + "\" rpy=\"0 0 0\"/><axis xyz=\"" +
         axis + "\"/><limit lower=\"" + lower + "\" upper=\"" + upper +
         "\" effort=\"0\" velocity=\"1\"/></joint>";
}

// ---- Errors ----

// Forward kinematics and frame Jacobians refuse sizes that are not the
// model's: a q of 3 values on KC-2 was read, and a Data of KC-1 written,
// past their ends (a helper's sweep of the C++ API: heap corruption).
TEST(KinematicsErrorTest, SizesOfAnotherModelAreRefused) {
  const Model kc2 = Model::FromUrdfFile(UrdfPath("kc2.urdf"), "base_link", "link_ee");
  const Model kc1 = Model::FromUrdfFile(UrdfPath("kc1.urdf"), "base_link", "link_ee");
  Data data(kc2);
  EXPECT_THAT(InputErrorMessage([&] { ForwardKinematics(kc2, data, VectorX::Zero(3)); }),
              HasSubstr("q has 3 values, the chain 11 joints"));
  Data other(kc1);
  EXPECT_THAT(
      InputErrorMessage([&] { ForwardKinematics(kc2, other, VectorX::Zero(kc2.num_joints())); }),
      HasSubstr("a Data of another model"));
  ForwardKinematics(kc2, data, VectorX::Zero(kc2.num_joints()));
  Matrix6X J(6, kc2.num_joints());
  EXPECT_THAT(InputErrorMessage([&] { FrameJacobian(kc2, data, kc2.num_frames(), J); }),
              HasSubstr("FrameJacobian: frame"));
  Matrix6X narrow(6, 3);
  EXPECT_THAT(InputErrorMessage([&] { FrameJacobian(kc2, data, kc2.tip_frame(), narrow); }),
              HasSubstr("J with 3 columns for 11 joints"));
  EXPECT_THAT(InputErrorMessage([&] { FrameJacobian(kc2, other, kc2.tip_frame(), J); }),
              HasSubstr("a Data of another model"));
}

TEST(ModelErrorTest, MissingFileNamesThePath) {
  const std::string path = "/nonexistent_dir_rcmik/missing_robot.urdf";
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "base", "tip"); }),
              HasSubstr(path));
}

TEST(ModelErrorTest, ADeviceOrADirectoryIsNamedAsOne) {
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile("/dev/zero", "base", "tip"); }),
              HasSubstr("/dev/zero: is a device, not a URDF file"));
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(RCMIK_DATA_DIR, "base", "tip"); }),
              HasSubstr(": is a directory, not a URDF file"));
}

TEST(ModelErrorTest, TextThatIsNotXmlNamesTheSource) {
  EXPECT_THAT(FromStringError("this is not XML at all"), HasSubstr(kSource));
  EXPECT_THAT(FromStringError(""), HasSubstr(kSource));
  EXPECT_THAT(FromStringError(R"(<robot name="r"><link name="base">)"), HasSubstr(kSource));
}

TEST(ModelErrorTest, FileThatIsNotXmlNamesThePath) {
  const std::string path = ::testing::TempDir() + "rcmik_model_test_not_xml.urdf";
  {
    std::ofstream out(path);
    out << "joint_1: revolute\nthis is YAML-ish, not XML\n";
  }
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "base", "tip"); }),
              HasSubstr(path));
  std::remove(path.c_str());
}

TEST(ModelErrorTest, MalformedUrdfNamesTheSource) {
  // Well-formed XML, but not a robot.
  EXPECT_THAT(FromStringError("<not_a_robot/>"), HasSubstr(kSource));
  // A joint whose child link does not exist.
  EXPECT_THAT(FromStringError(R"(<robot name="r"><link name="base"/>
    <joint name="j" type="fixed"><parent link="base"/><child link="ghost"/></joint></robot>)"),
              HasSubstr(kSource));
  // A revolute joint without <limit>.
  EXPECT_THAT(FromStringError(UrdfWithJoint(
                  R"(<joint name="j_nolimit" type="revolute"><parent link="mid"/>
                  <child link="tip"/><axis xyz="0 0 1"/></joint>)")),
              HasSubstr(kSource));
  // A number that is not a number.
  EXPECT_THAT(FromStringError(UrdfWithJoint(RevoluteJoint("j_text", "0 0 one"))),
              HasSubstr(kSource));
}

TEST(ModelErrorTest, NoSuchBaseLinkNamesLinkAndFile) {
  const std::string path = UrdfPath("kc1.urdf");
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "no_such_base", "link_ee"); }),
              AllOf(HasSubstr("no_such_base"), HasSubstr(path)));
}

TEST(ModelErrorTest, NoSuchTipLinkNamesLinkAndFile) {
  const std::string path = UrdfPath("kc1.urdf");
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "base_link", "no_such_tip"); }),
              AllOf(HasSubstr("no_such_tip"), HasSubstr(path)));
}

TEST(ModelErrorTest, TipNotBelowBaseNamesBothLinks) {
  const std::string path = UrdfPath("test_mixed.urdf");
  // Tip above the base.
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "l4", "l1"); }),
              AllOf(HasSubstr("l4"), HasSubstr("l1"), HasSubstr(path)));
  // Tip on another branch (side_link hangs off l3, tip is below l3).
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "side_link", "tip"); }),
              AllOf(HasSubstr("side_link"), HasSubstr("tip"), HasSubstr(path)));
  // Base on the side branch below the tip's ancestors.
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "tip", "side_tip"); }),
              AllOf(HasSubstr("side_tip"), HasSubstr(path)));
}

// A link with two parent joints: urdfdom keeps the one last by name, so the
// chain would depend on the joints' names; refused, naming both.
TEST(ModelErrorTest, ALinkWithTwoParentJointsNamesBoth) {
  for (const std::string extra : {"a_extra", "zz_extra"}) {
    const std::string xml = UrdfWithJoint(RevoluteJoint("j1", "0 0 1") + "<joint name=\"" + extra +
                                          "\" type=\"fixed\"><parent link=\"base\"/>" +
                                          "<child link=\"tip\"/></joint>");
    EXPECT_THAT(FromStringError(xml),
                AllOf(HasSubstr(kSource), HasSubstr("link 'tip' is the child of two joints"),
                      HasSubstr("'j1'"), HasSubstr("'" + extra + "'")));
  }
}

TEST(ModelErrorTest, ChainWithoutMovableJointNamesTheLinks) {
  const std::string path = UrdfPath("test_mixed.urdf");
  // l3 -> l3_offset is a single fixed joint.
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "l3", "l3_offset"); }),
              AllOf(HasSubstr("l3_offset"), HasSubstr(path)));
  // world -> base -> mount: fixed joints only.
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "world", "mount"); }),
              AllOf(HasSubstr("mount"), HasSubstr(path)));
  // Base == tip: an empty chain.
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfFile(path, "l2", "l2"); }),
              AllOf(HasSubstr("l2"), HasSubstr(path)));
}

TEST(ModelErrorTest, ZeroAxisNamesTheJoint) {
  EXPECT_THAT(FromStringError(UrdfWithJoint(RevoluteJoint("j_zero_axis", "0 0 0"))),
              AllOf(HasSubstr("j_zero_axis"), HasSubstr(kSource)));
  EXPECT_THAT(FromStringError(UrdfWithJoint(
                  R"(<joint name="j_zero_prismatic" type="prismatic"><parent link="mid"/>
                  <child link="tip"/><axis xyz="0 0 0"/>
                  <limit lower="0" upper="1" effort="0" velocity="1"/></joint>)")),
              AllOf(HasSubstr("j_zero_prismatic"), HasSubstr(kSource)));
}

// An axis is normalised without overflow or underflow: 1e200 1e200 0 is
// (1, 1, 0) / sqrt(2) (its plain norm overflowed and the joint was dead), and
// 1e-160 0 0 is x (it was reported as zero).
TEST(ModelTest, HugeAndTinyAxesKeepTheirDirection) {
  for (const auto& [xyz, expected] :
       {std::pair<std::string, Vector3>{"1e200 1e200 0", Vector3(1, 1, 0).normalized()},
        std::pair<std::string, Vector3>{"1e-160 0 0", Vector3::UnitX()}}) {
    const Model model =
        Model::FromUrdfString(UrdfWithJoint(RevoluteJoint("j", xyz)), "base", "tip", kSource);
    const Vector3& axis = model.frames()[model.joints()[0].frame].axis_J;
    EXPECT_LE((axis - expected).norm(), 1e-15) << xyz << ": " << axis.transpose();
  }
}

TEST(ModelErrorTest, NonFiniteAxisOrOriginIsRejected) {
  // The URDF number grammar has no nan / inf (urdfdom rejects them, and 1e999
  // overflows); whichever layer catches them, the message names the source.
  EXPECT_THAT(FromStringError(UrdfWithJoint(RevoluteJoint("j_nan_axis", "nan 0 1"))),
              HasSubstr(kSource));
  EXPECT_THAT(FromStringError(UrdfWithJoint(RevoluteJoint("j_inf_axis", "0 inf 1"))),
              HasSubstr(kSource));
  EXPECT_THAT(FromStringError(UrdfWithJoint(RevoluteJoint("j_nan_origin", "0 0 1", "nan 0 0"))),
              HasSubstr(kSource));
  EXPECT_THAT(FromStringError(UrdfWithJoint(RevoluteJoint("j_big_origin", "0 0 1", "0 1e999 0"))),
              HasSubstr(kSource));
}

// urdfdom's first message says what is wrong, a later one in which joint:
// the message keeps them all.
TEST(ModelErrorTest, UnparsableLimitsNameTheJoint) {
  EXPECT_THAT(FromStringError(UrdfWithJoint(
                  R"(<joint name="j_no_velocity" type="revolute"><parent link="mid"/>
                  <child link="tip"/><axis xyz="0 0 1"/>
                  <limit lower="-1" upper="1" effort="0"/></joint>)")),
              AllOf(HasSubstr("no velocity"), HasSubstr("j_no_velocity"), HasSubstr(kSource)));
  EXPECT_THAT(
      FromStringError(UrdfWithJoint(RevoluteJoint("j_text_limit", "0 0 1", "0 0 0.1", "abc", "1"))),
      AllOf(HasSubstr("abc"), HasSubstr("j_text_limit"), HasSubstr(kSource)));
}

TEST(ModelErrorTest, InvertedLimitsNameTheJoint) {
  EXPECT_THAT(
      FromStringError(UrdfWithJoint(RevoluteJoint("j_inverted", "0 0 1", "0 0 0.1", "1", "-1"))),
      AllOf(HasSubstr("j_inverted"), HasSubstr(kSource)));
  EXPECT_THAT(FromStringError(UrdfWithJoint(
                  R"(<joint name="j_inverted_prismatic" type="prismatic"><parent link="mid"/>
                  <child link="tip"/><axis xyz="1 0 0"/>
                  <limit lower="0.5" upper="0.2" effort="0" velocity="1"/></joint>)")),
              AllOf(HasSubstr("j_inverted_prismatic"), HasSubstr(kSource)));
}

// urdfdom reads a <limit> without lower and upper as [0, 0]: refused, not a
// joint locked without a word. Equal nonzero limits still hold a joint on purpose.
TEST(ModelErrorTest, ALimitWithoutItsRangeNamesTheJoint) {
  EXPECT_THAT(FromStringError(UrdfWithJoint(
                  R"(<joint name="j_no_range" type="revolute"><parent link="mid"/>
                  <child link="tip"/><axis xyz="0 0 1"/>
                  <limit effort="10" velocity="1"/></joint>)")),
              AllOf(HasSubstr("j_no_range"), HasSubstr("both 0"), HasSubstr(kSource)));
  EXPECT_THAT(FromStringError(UrdfWithJoint(
                  R"(<joint name="j_no_range_prismatic" type="prismatic"><parent link="mid"/>
                  <child link="tip"/><axis xyz="1 0 0"/>
                  <limit effort="10" velocity="1"/></joint>)")),
              AllOf(HasSubstr("j_no_range_prismatic"), HasSubstr(kSource)));
  const Model held = Model::FromUrdfString(
      UrdfWithJoint(RevoluteJoint("j_held", "0 0 1", "0 0 0.1", "0.3", "0.3")), "base", "tip");
  EXPECT_EQ(held.lower_limits()[0], 0.3);
  EXPECT_EQ(held.upper_limits()[0], 0.3);
}

TEST(ModelErrorTest, PlanarAndFloatingJointsNameTheJoint) {
  EXPECT_THAT(FromStringError(UrdfWithJoint(
                  R"(<joint name="j_planar" type="planar"><parent link="mid"/>
                  <child link="tip"/><axis xyz="0 0 1"/></joint>)")),
              AllOf(HasSubstr("j_planar"), HasSubstr(kSource)));
  EXPECT_THAT(FromStringError(UrdfWithJoint(
                  R"(<joint name="j_floating" type="floating"><parent link="mid"/>
                  <child link="tip"/></joint>)")),
              AllOf(HasSubstr("j_floating"), HasSubstr(kSource)));
}

TEST(ModelErrorTest, FrameIndexOfALinkOffTheChainNamesTheLink) {
  const Model model = Model::FromUrdfFile(UrdfPath("test_mixed.urdf"), "base", "tip");
  EXPECT_THAT(InputErrorMessage([&] { model.FrameIndex("side_link"); }), HasSubstr("side_link"));
  EXPECT_THAT(InputErrorMessage([&] { model.FrameIndex("world"); }), HasSubstr("world"));
  EXPECT_THAT(InputErrorMessage([&] { model.FrameIndex("no_such_link"); }),
              HasSubstr("no_such_link"));
}

TEST(ModelErrorTest, CheckConfigurationNamesWhat) {
  const Model model = Model::FromUrdfFile(UrdfPath("kc1.urdf"), "base_link", "link_ee");
  EXPECT_NO_THROW(model.CheckConfiguration(VectorX::Zero(9), "q0"));
  EXPECT_THAT(InputErrorMessage([&] { model.CheckConfiguration(VectorX::Zero(8), "q_short"); }),
              HasSubstr("q_short"));
  EXPECT_THAT(InputErrorMessage([&] { model.CheckConfiguration(VectorX::Zero(11), "q_long"); }),
              HasSubstr("q_long"));
  VectorX q = VectorX::Zero(9);
  q[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(InputErrorMessage([&] { model.CheckConfiguration(q, "q_nan"); }), HasSubstr("q_nan"));
  q[4] = kInf;
  EXPECT_THAT(InputErrorMessage([&] { model.CheckConfiguration(q, "q_inf"); }), HasSubstr("q_inf"));
}

// ---- A loaded chain ----

TEST(ModelTest, Kc1JointsFramesAndLimits) {
  const std::string path = UrdfPath("kc1.urdf");
  const Model model = Model::FromUrdfFile(path, "base_link", "link_ee");
  EXPECT_THAT(model.source(), HasSubstr("kc1.urdf"));
  EXPECT_EQ(model.base_link(), "base_link");
  EXPECT_EQ(model.tip_link(), "link_ee");
  EXPECT_THAT(model.joint_names(),
              ElementsAre("joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6",
                          "joint_7", "joint_pitch", "joint_yaw"));
  ASSERT_EQ(model.num_joints(), 9);

  const std::vector<std::string> links = {"base_link",
                                          "shoulder_link",
                                          "half_arm_1_link",
                                          "half_arm_2_link",
                                          "forearm_link",
                                          "spherical_wrist_1_link",
                                          "spherical_wrist_2_link",
                                          "bracelet_link",
                                          "forceps_base_link",
                                          "interface_link",
                                          "pitch_link",
                                          "yaw_link",
                                          "link_ee"};
  const std::vector<std::string> joints = {
      "",        "joint_1", "joint_2",        "joint_3",         "joint_4",     "joint_5",
      "joint_6", "joint_7", "joint_robot_ee", "joint_interface", "joint_pitch", "joint_yaw",
      "joint_ee"};
  const std::vector<int> joint_index = {-1, 0, 1, 2, 3, 4, 5, 6, -1, -1, 7, 8, -1};
  ASSERT_EQ(model.num_frames(), static_cast<int>(links.size()));
  EXPECT_EQ(model.tip_frame(), model.num_frames() - 1);
  for (int f = 0; f < model.num_frames(); ++f) {
    const Frame& frame = model.frames()[f];
    EXPECT_EQ(frame.link, links[f]) << "frame " << f;
    EXPECT_EQ(frame.joint, joints[f]) << "frame " << f;
    EXPECT_EQ(frame.parent, f - 1) << "frame " << f;
    EXPECT_EQ(frame.joint_index, joint_index[f]) << "frame " << f;
    EXPECT_EQ(model.FrameIndex(links[f]), f);
    EXPECT_EQ(model.FindFrame(links[f]), f);
    if (frame.joint_index >= 0) {
      EXPECT_EQ(model.joints()[frame.joint_index].frame, f) << links[f];
      EXPECT_LE((frame.axis_J - Vector3::UnitZ()).norm(), kExactTolerance) << links[f];
    }
  }
  EXPECT_EQ(model.FindFrame("no_such_link"), -1);

  // Limits: +-4 pi, +-2.41, +-2.66, +-2.23 on the arm, +-pi/2 on the tool.
  const double four_pi = 4.0 * M_PI;
  const std::vector<double> upper = {four_pi, 2.41,    four_pi,  2.66,    four_pi,
                                     2.23,    four_pi, M_PI / 2, M_PI / 2};
  const std::vector<double> velocity = {0.8727, 0.8727, 0.8727, 0.8727, 0.8727,
                                        0.8727, 0.8727, 5.2,    5.2};
  for (int j = 0; j < 9; ++j) {
    const Joint& joint = model.joints()[j];
    EXPECT_EQ(joint.type, JointType::kRevolute) << joint.name;
    EXPECT_NEAR(joint.upper, upper[j], kExactTolerance) << joint.name;
    EXPECT_NEAR(joint.lower, -upper[j], kExactTolerance) << joint.name;
    EXPECT_EQ(model.upper_limits()[j], joint.upper) << joint.name;
    EXPECT_EQ(model.lower_limits()[j], joint.lower) << joint.name;
    EXPECT_NEAR(joint.max_velocity, velocity[j], kExactTolerance) << joint.name;
    EXPECT_EQ(model.velocity_limits()[j], joint.max_velocity) << joint.name;
  }

  // The same text loaded from a string names its source.
  std::ifstream in(path);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Model from_string = Model::FromUrdfString(xml, "base_link", "link_ee", "kc1 text");
  EXPECT_EQ(from_string.source(), "kc1 text");
  EXPECT_EQ(from_string.joint_names(), model.joint_names());
  EXPECT_EQ(from_string.num_frames(), model.num_frames());
}

TEST(ModelTest, MixedChainTypesAxesLimitsAndOrigins) {
  const Model model = Model::FromUrdfFile(UrdfPath("test_mixed.urdf"), "base", "tip");
  EXPECT_THAT(model.joint_names(), ElementsAre("j1_rev_x", "j2_pri_y", "j3_cont", "j4_rev_oblique",
                                               "j5_pri_oblique", "j6_rev_negz"));
  ASSERT_EQ(model.num_joints(), 6);
  // base, mount, l1, l2, l3, l3_offset, l4, l5, l6, tip; no world, no side branch.
  ASSERT_EQ(model.num_frames(), 10);
  EXPECT_EQ(model.base_link(), "base");
  EXPECT_EQ(model.FindFrame("world"), -1);
  EXPECT_EQ(model.FindFrame("side_link"), -1);
  EXPECT_EQ(model.FindFrame("side_tip"), -1);
  EXPECT_EQ(model.FrameIndex("l3"), 4);
  EXPECT_EQ(model.FrameIndex("l3_offset"), 5);
  EXPECT_EQ(model.frames()[5].joint_index, -1);

  const std::vector<JointType> types = {JointType::kRevolute,   JointType::kPrismatic,
                                        JointType::kContinuous, JointType::kRevolute,
                                        JointType::kPrismatic,  JointType::kRevolute};
  const std::vector<Vector3> axes = {Vector3::UnitX(),
                                     Vector3::UnitY(),  // written "0 2 0"
                                     Vector3(0.3, -0.5, 0.8).normalized(),
                                     Vector3(1, 1, 1).normalized(),
                                     Vector3(-1, 0, 0.5).normalized(),
                                     -Vector3::UnitZ()};
  const std::vector<int> frames = {2, 3, 4, 6, 7, 8};
  const std::vector<double> lower = {-2.0, -0.1, -kInf, -M_PI / 2, 0.0, -3.0};
  const std::vector<double> upper = {2.5, 0.2, kInf, M_PI / 2, 0.15, 1.0};
  const std::vector<double> velocity = {1.5, 0.25, kInf, 2.0, 0.1, 3.0};
  for (int j = 0; j < 6; ++j) {
    const Joint& joint = model.joints()[j];
    EXPECT_EQ(joint.type, types[j]) << joint.name;
    EXPECT_EQ(joint.frame, frames[j]) << joint.name;
    EXPECT_EQ(model.frames()[joint.frame].joint_index, j) << joint.name;
    EXPECT_EQ(model.frames()[joint.frame].joint, joint.name);
    const Vector3& axis = model.frames()[joint.frame].axis_J;
    EXPECT_LE((axis - axes[j]).norm(), kExactTolerance)
        << joint.name << " axis_J " << axis.transpose() << ", expected " << axes[j].transpose();
    if (std::isinf(lower[j])) {
      EXPECT_EQ(joint.lower, lower[j]) << joint.name;
      EXPECT_EQ(joint.upper, upper[j]) << joint.name;
    } else {
      EXPECT_NEAR(joint.lower, lower[j], kExactTolerance) << joint.name;
      EXPECT_NEAR(joint.upper, upper[j], kExactTolerance) << joint.name;
    }
    if (std::isinf(velocity[j])) {
      EXPECT_EQ(joint.max_velocity, velocity[j]) << joint.name;
    } else {
      EXPECT_NEAR(joint.max_velocity, velocity[j], kExactTolerance) << joint.name;
    }
  }

  // Rotated fixed joint: mount_joint xyz (0.1, 0, 0.05), rpy (0.1, 0.2, 0.3),
  // R = Rz(yaw) Ry(pitch) Rx(roll).
  const Frame& mount = model.frames()[1];
  EXPECT_EQ(mount.link, "mount");
  EXPECT_EQ(mount.joint, "mount_joint");
  const Matrix3 R =
      (Eigen::AngleAxisd(0.3, Vector3::UnitZ()) * Eigen::AngleAxisd(0.2, Vector3::UnitY()) *
       Eigen::AngleAxisd(0.1, Vector3::UnitX()))
          .toRotationMatrix();
  EXPECT_LE((mount.X_PJ.translation() - Vector3(0.1, 0.0, 0.05)).norm(), kExactTolerance)
      << mount.X_PJ.translation().transpose();
  EXPECT_LE((mount.X_PJ.linear() - R).norm(), kExactTolerance)
      << "rcmik:\n"
      << mount.X_PJ.linear() << "\nexpected:\n"
      << R;
}

TEST(ModelTest, SubChainStartsAtTheGivenBase) {
  // Base below the URDF root and below a movable joint; tip before the end.
  const Model model = Model::FromUrdfFile(UrdfPath("test_mixed.urdf"), "l1", "l5");
  EXPECT_THAT(model.joint_names(),
              ElementsAre("j2_pri_y", "j3_cont", "j4_rev_oblique", "j5_pri_oblique"));
  EXPECT_EQ(model.base_link(), "l1");
  EXPECT_EQ(model.tip_link(), "l5");
  EXPECT_EQ(model.frames()[0].joint, "");
  EXPECT_EQ(model.frames()[0].parent, -1);
  EXPECT_EQ(model.FindFrame("mount"), -1);
  EXPECT_EQ(model.FindFrame("l6"), -1);
}

TEST(ModelTest, ContinuousJointLimitsAreInfiniteEvenIfWritten) {
  // URDF ignores lower / upper on a continuous joint; the velocity limit holds.
  const Model model = Model::FromUrdfString(
      UrdfWithJoint(R"(<joint name="j_cont" type="continuous"><parent link="mid"/>
        <child link="tip"/><axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="0" velocity="4"/></joint>)"),
      "base", "tip", kSource);
  ASSERT_EQ(model.num_joints(), 1);
  EXPECT_EQ(model.joints()[0].type, JointType::kContinuous);
  EXPECT_EQ(model.joints()[0].lower, -kInf);
  EXPECT_EQ(model.joints()[0].upper, kInf);
  EXPECT_EQ(model.joints()[0].max_velocity, 4.0);
  EXPECT_EQ(model.source(), kSource);
}

}  // namespace
}  // namespace rcmik
