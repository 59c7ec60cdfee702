#include "tests/support/synthetic_chain.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"

namespace rcmik::testing {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kTotalPitchBend = 0.4;     // rad, summed over the pitch joints at q_ref
constexpr double kTotalYawBend = 0.2;       // rad, summed over the yaw joints at q_ref
constexpr double kHelixRisePerTurn = 0.01;  // m (paper eq. 22)

bool IsPitch(int tool_joint) { return tool_joint % 2 == 0; }  // 0-based: pitch, yaw, pitch, ...

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("synthetic chain: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string SyntheticChainUrdf(const std::string& kc1_urdf_path, int num_joints) {
  const int k = num_joints - kSyntheticArmJoints;
  if (k < 2) {
    throw std::invalid_argument(
        "synthetic chain: num_joints must be >= 9 (a pitch and a yaw), got " +
        std::to_string(num_joints));
  }
  std::string urdf = ReadFile(kc1_urdf_path);
  const std::size_t end = urdf.rfind("</robot>");
  if (end == std::string::npos) throw std::runtime_error(kc1_urdf_path + ": no </robot>");
  std::ostringstream tool;
  tool << std::setprecision(17);
  tool << "  <!-- synthetic tool, " << k << " joints (tests/support/synthetic_chain.h) -->\n";
  for (int j = 1; j <= k + 1; ++j) {
    const bool last = j == k + 1;
    const std::string parent = j == 1 ? "interface_link" : "tool_link_" + std::to_string(j - 1);
    const std::string child = last ? "tool_tip" : "tool_link_" + std::to_string(j);
    const double offset =
        j == 1 ? kSyntheticShaftLength : (last ? kSyntheticTipOffset : kSyntheticLinkLength);
    tool << "  <link name=\"" << child << "\"/>\n";
    tool << "  <joint name=\""
         << (last ? std::string("tool_tip_joint") : "tool_joint_" + std::to_string(j))
         << "\" type=\"" << (last ? "fixed" : "revolute") << "\">\n";
    tool << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n";
    tool << "    <origin xyz=\"0 0 " << offset << "\" rpy=\"0 0 0\"/>\n";
    if (!last) {
      tool << "    <axis xyz=\"" << (IsPitch(j - 1) ? "1 0 0" : "0 1 0") << "\"/>\n";
      tool << "    <limit lower=\"" << -kSyntheticJointLimit << "\" upper=\""
           << kSyntheticJointLimit << "\" effort=\"0\" velocity=\"" << kSyntheticJointVelocity
           << "\"/>\n";
    }
    tool << "  </joint>\n";
  }
  urdf.insert(end, tool.str());
  return urdf;
}

SyntheticChain MakeSyntheticChain(const std::string& kc1_urdf_path, int num_joints,
                                  int path_points) {
  std::string urdf = SyntheticChainUrdf(kc1_urdf_path, num_joints);
  const std::string name = "synthetic_n" + std::to_string(num_joints);
  Model model = Model::FromUrdfString(urdf, "base_link", "tool_tip", name);
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error("synthetic chain " + name + ": " + what);
  };
  if (model.num_joints() != num_joints)
    fail("has " + std::to_string(model.num_joints()) + " joints");

  // KC's q0 on the arm; the tool bent evenly so that the total bend does not grow with k.
  const int k = num_joints - kSyntheticArmJoints;
  const int pitch_joints = (k + 1) / 2, yaw_joints = k / 2;
  VectorX q_ref(num_joints);
  q_ref.head(kSyntheticArmJoints) << 0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0;
  for (int j = 0; j < k; ++j) {
    q_ref[kSyntheticArmJoints + j] =
        IsPitch(j) ? kTotalPitchBend / pitch_joints : kTotalYawBend / yaw_joints;
  }
  if ((q_ref.array() < model.lower_limits().array()).any() ||
      (q_ref.array() > model.upper_limits().array()).any()) {
    fail("q_ref outside the joint limits");
  }

  Data data(model);
  ForwardKinematics(model, data, q_ref);
  const int pre = model.FrameIndex("interface_link"), post = model.FrameIndex("tool_link_1");
  const Vector3 p_pre = data.X_BF[pre].translation(), p_post = data.X_BF[post].translation();
  const Vector3 trocar = p_pre + kSyntheticTrocarFraction * (p_post - p_pre);
  const RcmGeometry rcm = RcmGeometry::FromLinks(model, "interface_link", "tool_link_1", trocar);
  RcmState rcm_state(model);
  if (!ComputeRcm(model, data, rcm, rcm_state) || rcm_state.error > 1e-12) {
    fail("RCM error at q_ref " + std::to_string(rcm_state.error) + " m");
  }
  Matrix6X J(6, num_joints);
  FrameJacobian(model, data, model.tip_frame(), J);
  const double m = Manipulability(J);
  if (!(m > 1e-3)) fail("m(q_ref) = " + std::to_string(m) + " (near a singularity)");

  // Helix of the tip (paper eq. 22 with s = i / kSyntheticPointsPerTurn turns).
  const Pose X_ref = data.X_BF[model.tip_frame()];
  std::vector<Pose> path;
  for (int i = 0; i < path_points; ++i) {
    const double s = static_cast<double>(i) / kSyntheticPointsPerTurn;
    Pose X = X_ref;
    X.translation() +=
        Vector3(kSyntheticHelixRadius * (std::cos(2 * kPi * s) - 1.0),
                kSyntheticHelixRadius * std::sin(2 * kPi * s), kHelixRisePerTurn * s);
    path.push_back(X);
  }
  if (!path[0].isApprox(X_ref, 1e-15)) fail("path[0] is not FK(q_ref)");
  return SyntheticChain{std::move(urdf), "base_link",      "tool_tip", "interface_link",
                        "tool_link_1",   std::move(model), rcm,        std::move(q_ref),
                        std::move(path)};
}

}  // namespace rcmik::testing
