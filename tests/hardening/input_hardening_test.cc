// Bad input through the library API (issue 6, part 1): the cases that
// tests/kinematics/model_test.cc and tests/problems/scenario_test.cc do not
// already cover. docs/reliability.md lists every case and its test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "tests/hardening/hardening_support.h"

namespace rcmik {
namespace {

using ::testing::AllOf;
using testing::DataFile;
using ::testing::HasSubstr;
using testing::ScenarioText;
using testing::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const char kKc1Orientation[] = "orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]";

// ---- URDF ----

// Found by fuzz_urdf (tests/data/fuzz_regressions/urdf-joint-cycle-*): a
// joint whose parent is its own child link passes urdfdom, and the walk from
// the tip to the base never ended.
TEST(UrdfInputTest, JointCycleIsAnInputErrorNamingTheLink) {
  const std::string urdf = R"(<robot name="cycle">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="1"/></joint>
</robot>)";
  EXPECT_THAT(InputErrorMessage([&] { Model::FromUrdfString(urdf, "base", "b", "cycle.urdf"); }),
              HasSubstr("cycle.urdf: link 'b' is its own ancestor"));
}

// ---- Scenario files ----

// |R^T R - I|_F <= 1e-6 is a rotation: a row perturbed by d gives about
// sqrt(2) d, so d = 5e-7 passes and d = 1e-6 does not.
TEST(ScenarioInputTest, OrientationToleranceIs1e6) {
  const TempDir dir;
  const std::string inside = dir.Write(
      "inside.yaml", ScenarioText("kc1_helix_rcm", {{kKc1Orientation,
                                                     "orientation: [[0, 0, 1], [1, 0, 0], "
                                                     "[0, 1, 5.0e-7]]"}}));
  EXPECT_NO_THROW(LoadScenario(inside));
  const std::string outside = dir.Write(
      "outside.yaml", ScenarioText("kc1_helix_rcm", {{kKc1Orientation,
                                                      "orientation: [[0, 0, 1], [1, 0, 0], "
                                                      "[0, 1, 1.0e-6]]"}}));
  EXPECT_THAT(InputErrorMessage([&] { LoadScenario(outside); }),
              HasSubstr(outside + ": path.orientation: is not a rotation matrix"));
}

TEST(ScenarioInputTest, NonFiniteValuesSetInCodeAreRejectedByInstantiate) {
  const Scenario good = LoadScenario(DataFile("scenarios/kc1_helix_rcm.yaml"));
  const std::string file = good.file;
  {
    Scenario s = good;
    s.rcm->trocar.y() = kNaN;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": rcm.trocar: is not finite"));
  }
  {
    Scenario s = good;
    s.path.center.z() = kInf;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": path.center: is not finite"));
  }
  {
    Scenario s = good;
    s.path.radius = kNaN;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": path.radius: must be a finite number > 0"));
  }
  {
    Scenario s = good;
    s.path.orientation(1, 2) = kNaN;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": path.orientation: has a non-finite entry"));
  }
  {
    Scenario s = good;
    s.q0[2] = -kInf;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": q0[2] (joint_3): is not finite"));
  }
  {
    Scenario s = good;
    s.solver.max_time_ms = kNaN;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": solver.max_time_ms"));
  }
}

TEST(ScenarioInputTest, UnknownSolverNameListsTheRegisteredNames) {
  const std::string message = InputErrorMessage([] { CreateSolver("hqp_typo"); });
  EXPECT_THAT(message, HasSubstr("hqp_typo"));
  for (const std::string& name : SolverNames()) EXPECT_THAT(message, HasSubstr(name));
}

// ---- RCM ----

TEST(RcmInputTest, SameShaftLinkTwiceIsAnInputError) {
  const TempDir dir;
  const std::string file = dir.Write(
      "same.yaml",
      ScenarioText("kc1_helix_rcm", {{"shaft_to: pitch_link", "shaft_to: interface_link"}}));
  EXPECT_THAT(InputErrorMessage([&] { LoadScenario(file); }),
              HasSubstr(file + ": rcm.shaft_to: link 'interface_link' must come after "
                               "rcm.shaft_from 'interface_link'"));
}

// Two different links whose origins coincide at q0 leave the shaft line
// undefined from the first point on: rejected when the scenario is loaded.
TEST(RcmInputTest, ShaftLinksThatCoincideAtQ0AreAnInputErrorNamingBothLinks) {
  const TempDir dir;
  const std::string urdf = dir.Write("coincident.urdf", testing::CoincidentShaftUrdf());
  const std::string file =
      dir.Write("coincident.yaml",
                "chain: {urdf: coincident.urdf, base: base, tip: tip}\n"
                "rcm: {trocar: [0.0, 0.05, 0.75], shaft_from: shaft_a, shaft_to: shaft_b}\n"
                "q0: [0, 0, 0, 0, 0, 0, 0, 0]\n"
                "path: {type: helix, center: [0.0, 0.0, 0.8], radius: 0.01, points: 10,\n"
                "       orientation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadScenario(file); }),
              AllOf(HasSubstr(file + ": rcm: "), HasSubstr("'shaft_a'"), HasSubstr("'shaft_b'"),
                    HasSubstr("coincide")));
}

// Without q0 (start: auto) the shaft is checked at the joint-range
// midpoints, where the start search begins, unless a joint between the shaft
// links can part them (the search's restarts start elsewhere): fixed joints
// alone are refused at load; a prismatic joint at the midpoint 0 of a
// symmetric range is not (it was, though restarts find starts).
TEST(RcmInputTest, WithoutQ0OnlyShaftLinksThatAlwaysCoincideAreRefused) {
  const TempDir dir;
  dir.Write("coincident.urdf", testing::CoincidentShaftUrdf());
  const std::string fixed =
      dir.Write("fixed.yaml",
                "chain: {urdf: coincident.urdf, base: base, tip: tip}\n"
                "rcm: {trocar: [0.0, 0.05, 0.75], shaft_from: shaft_a, shaft_to: shaft_b}\n"
                "path: {type: helix, center: [0.0, 0.0, 0.8], radius: 0.01, points: 10,\n"
                "       orientation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadScenario(fixed); }),
              HasSubstr("have the same origin at every configuration"));
  // A 3-joint arm whose shaft links a -> b are joined by `joint` (type and
  // limits) at a zero offset; the scenario file of its RCM, named `name`.
  const auto shaft_arm = [&](const std::string& name, const std::string& joint) {
    dir.Write(name + ".urdf", R"(<robot name=")" + name + R"(">
  <link name="base"/><link name="a"/><link name="b"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="0" velocity="1"/></joint>
  )" + joint + R"(
  <joint name="j3" type="revolute"><parent link="b"/><child link="tip"/>
    <origin xyz="0 0 0.1"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="0" velocity="1"/></joint>
</robot>)");
    return dir.Write(name + ".yaml",
                     "chain: {urdf: " + name +
                         ".urdf, base: base, tip: tip}\n"
                         "rcm: {trocar: [0.0, 0.0, 0.4], shaft_from: a, shaft_to: b}\n"
                         "path: {type: helix, center: [0.0, 0.0, 0.5], radius: 0.01, points: 10,\n"
                         "       orientation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n");
  };
  const std::string prismatic = shaft_arm(
      "prismatic", R"(<joint name="insert" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-0.2" upper="0.2" effort="0" velocity="1"/></joint>)");
  EXPECT_NO_THROW(LoadScenario(prismatic));
  // A revolute joint about the shaft link's origin moves no origin: refused
  // as the fixed joint is (it had been accepted as "movable", every solve then
  // numerical_error; a helper's sweep).
  const std::string revolute = shaft_arm(
      "revolute", R"(<joint name="spin" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="0" velocity="1"/></joint>)");
  EXPECT_THAT(InputErrorMessage([&] { LoadScenario(revolute); }),
              HasSubstr("shaft links 'a' and 'b' have the same origin at every configuration"));
}

TEST(RcmInputTest, FromLinksNamesTheLinks) {
  const Model model = Model::FromUrdfFile(DataFile("urdf/kc1.urdf"), "base_link", "link_ee");
  const Vector3 trocar(0.406, -0.024, 0.415);
  EXPECT_THAT(InputErrorMessage(
                  [&] { RcmGeometry::FromLinks(model, "pitch_link", "interface_link", trocar); }),
              AllOf(HasSubstr("'interface_link'"), HasSubstr("'pitch_link'")));
  EXPECT_THAT(
      InputErrorMessage([&] { RcmGeometry::FromLinks(model, "pitch_link", "pitch_link", trocar); }),
      HasSubstr("'pitch_link'"));
  EXPECT_THAT(InputErrorMessage(
                  [&] { RcmGeometry::FromLinks(model, "interface_link", "no_such_link", trocar); }),
              HasSubstr("'no_such_link'"));
  EXPECT_THAT(InputErrorMessage([&] {
                RcmGeometry::FromLinks(model, "interface_link", "pitch_link",
                                       Vector3(0.4, kNaN, 0.4));
              }),
              HasSubstr("trocar"));
}

// ---- Singular configurations ----

struct SingularCase {
  const char* name;
  const char* urdf;
  const char* tip;
  int wrist_joint;  // joint_6: at 0 the axes of joint_5 and joint_7 align
};

// At the stretched arm (q = 0: joints 1, 3, 5, 7 on one line) and at an
// aligned wrist, kinematics, m, its gradient and the RCM stay finite; on the
// 7-joint arm alone the stretched pose is exactly singular (m = 0).
TEST(SingularConfigurationTest, StretchedArmAndAlignedWristGiveFiniteKinematics) {
  const Vector3 trocar(0.406, -0.024, 0.415);
  for (const char* urdf : {"urdf/kc1.urdf", "urdf/kc2.urdf"}) {
    for (const char* tip : {"interface_link", "link_ee"}) {
      const Model model = Model::FromUrdfFile(DataFile(urdf), "base_link", tip);
      const int n = model.num_joints();
      VectorX stretched = VectorX::Zero(n);
      VectorX aligned_wrist = VectorX::Zero(n);
      aligned_wrist[1] = -0.17;
      aligned_wrist[3] = 1.31;  // q0's elbow, wrist joint_6 at 0
      for (const VectorX& q : {stretched, aligned_wrist}) {
        SCOPED_TRACE(std::string(urdf) + " -> " + tip + " q = " + std::to_string(q[1]) + ", " +
                     std::to_string(q[3]));
        Data data(model);
        ForwardKinematics(model, data, q);
        Matrix6X J(6, n);
        FrameJacobian(model, data, model.tip_frame(), J);
        ManipulabilityWorkspace workspace(n);
        VectorX gradient(n);
        const double m =
            ManipulabilityAndGradient(J, ManipulabilityKind::kFull, workspace, gradient);
        EXPECT_TRUE(J.allFinite());
        EXPECT_TRUE(std::isfinite(m) && m >= 0.0);
        EXPECT_TRUE(gradient.allFinite());
        if (n == 7 && q.isZero()) {
          EXPECT_LT(m, 1e-12);
        }
        if (model.FindFrame("pitch_link") >= 0 || model.FindFrame("pitch_link_1") >= 0) {
          const std::string post =
              model.FindFrame("pitch_link") >= 0 ? "pitch_link" : "pitch_link_1";
          const RcmGeometry rcm = RcmGeometry::FromLinks(model, "interface_link", post, trocar);
          RcmState state(model);
          ASSERT_TRUE(ComputeRcm(model, data, rcm, state));
          EXPECT_TRUE(std::isfinite(state.error) && state.J_rcm.allFinite());
        }
      }
    }
  }
}

}  // namespace
}  // namespace rcmik
