#include "cli/kinematics_command.h"

#include <nlohmann/json.hpp>
#include <ostream>

#include "cli/arguments.h"
#include "cli/exit_codes.h"
#include "cli/json_output.h"
#include "kinematics/data.h"
#include "kinematics/manipulability.h"
#include "kinematics/rcm.h"

namespace rcmik::cli {

void RunKinematics(const KinematicsArguments& args, std::ostream& out) {
  const Model model = Model::FromUrdfFile(args.urdf, args.base, args.tip);
  const int n = model.num_joints();
  const std::vector<double> values = ParseNumberList(args.q, "--q", n);
  const VectorX q = Eigen::Map<const VectorX>(values.data(), n);

  Data data(model);
  ForwardKinematics(model, data, q);
  Matrix6X J(6, n);
  FrameJacobian(model, data, model.tip_frame(), J);
  ManipulabilityWorkspace workspace(n);
  VectorX gradient(n);
  const double m = ManipulabilityAndGradient(J, ManipulabilityKind::kFull, workspace, gradient);
  const Pose& X_BE = data.X_BF[model.tip_frame()];

  nlohmann::ordered_json report;
  report["joints"] = model.joint_names();
  report["position"] = VectorJson(X_BE.translation());
  report["rotation"] = MatrixJson(X_BE.linear());
  report["jacobian"] = MatrixJson(J);
  report["manipulability"] = m;
  report["manipulability_gradient"] = VectorJson(gradient);

  if (args.trocar) {
    if (args.shaft_from.empty() || args.shaft_to.empty()) {
      throw UsageError("--trocar needs --shaft-from and --shaft-to");
    }
    const RcmGeometry rcm = RcmGeometry::FromLinks(model, args.shaft_from, args.shaft_to,
                                                   ParseVector3(*args.trocar, "--trocar"));
    RcmState state(model);
    if (!ComputeRcm(model, data, rcm, state)) {
      throw UsageError("--shaft-from '" + args.shaft_from + "' and --shaft-to '" + args.shaft_to +
                       "' have coincident origins at this q: the shaft line is undefined");
    }
    nlohmann::ordered_json rcm_report;
    rcm_report["point"] = VectorJson(state.p_rcm_B);
    rcm_report["error"] = state.error;
    rcm_report["shaft_fraction"] = state.shaft_fraction;
    rcm_report["jacobian"] = MatrixJson(state.J_rcm);
    report["rcm"] = rcm_report;
  } else if (!args.shaft_from.empty() || !args.shaft_to.empty()) {
    throw UsageError("--shaft-from / --shaft-to need --trocar");
  }
  out << report.dump(2) << "\n";
}

}  // namespace rcmik::cli
