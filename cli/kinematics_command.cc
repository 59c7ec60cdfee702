#include "cli/kinematics_command.h"

#include <nlohmann/json.hpp>
#include <ostream>

#include "cli/arguments.h"
#include "cli/exit_codes.h"
#include "cli/json_output.h"
#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/rcm.h"

namespace rcmik::cli {

nlohmann::ordered_json KinematicsJson(const Model& model, const Eigen::Ref<const VectorX>& q,
                                      const std::optional<KinematicsRcm>& rcm_links) {
  const int n = model.num_joints();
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

  if (rcm_links) {
    const RcmGeometry rcm = RcmGeometry::FromLinks(model, rcm_links->shaft_from,
                                                   rcm_links->shaft_to, rcm_links->trocar);
    RcmState state(model);
    if (!ComputeRcm(model, data, rcm, state)) {
      // Worded for the command line and Python alike (--shaft-from /
      // --shaft-to, shaft=(shaft_from, shaft_to)).
      throw UsageError("the shaft links '" + rcm_links->shaft_from + "' and '" +
                       rcm_links->shaft_to +
                       "' have coincident origins at this q: the shaft line is undefined");
    }
    nlohmann::ordered_json rcm_report;
    rcm_report["point"] = VectorJson(state.p_rcm_B);
    // "error" as track and ik report it (to the shaft segment); "line_error"
    // eq. 17's (to the shaft's line); equal while 0 <= shaft_fraction <= 1.
    rcm_report["error"] = state.segment_error;
    rcm_report["line_error"] = state.error;
    rcm_report["shaft_fraction"] = state.shaft_fraction;
    rcm_report["jacobian"] = MatrixJson(state.J_rcm);
    report["rcm"] = rcm_report;
  }
  return report;
}

void RunKinematics(const KinematicsArguments& args, std::ostream& out) {
  const Model model = Model::FromUrdfFile(args.urdf, args.base, args.tip);
  const int n = model.num_joints();
  const std::vector<double> values = ParseNumberList(args.q, "--q", n);
  const VectorX q = Eigen::Map<const VectorX>(values.data(), n);

  std::optional<KinematicsRcm> rcm;
  if (args.trocar) {
    if (args.shaft_from.empty() || args.shaft_to.empty()) {
      throw UsageError("--trocar needs --shaft-from and --shaft-to");
    }
    rcm = KinematicsRcm{ParseVector3(*args.trocar, "--trocar"), args.shaft_from, args.shaft_to};
  } else if (!args.shaft_from.empty() || !args.shaft_to.empty()) {
    throw UsageError("--shaft-from / --shaft-to need --trocar");
  }
  out << KinematicsJson(model, q, rcm).dump(2) << "\n";
}

}  // namespace rcmik::cli
