// Solves one RCM-constrained point on KC-2 (Kinova Gen3 + 5-DOF tool) with the
// strict hierarchical QP `hqp`, through an installed rcmik. The trocar and the
// start configuration q0 are KC-2's (docs/chains.md); the target is the tip
// pose at q0 moved 5 mm down (-z of base_link), orientation unchanged.
//
// Usage: solve_one_point <path to kc2.urdf>
#include <rcmik/kinematics/data.h>
#include <rcmik/kinematics/input_error.h>
#include <rcmik/kinematics/model.h>
#include <rcmik/kinematics/rcm.h>
#include <rcmik/problems/settings.h>
#include <rcmik/solvers/registry.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <kc2.urdf>\n", argv[0]);
    return 2;
  }
  try {
    const rcmik::Model model = rcmik::Model::FromUrdfFile(argv[1], "base_link", "link_ee");
    const rcmik::RcmGeometry rcm = rcmik::RcmGeometry::FromLinks(
        model, "interface_link", "pitch_link_1", rcmik::Vector3(0.406, -0.024, 0.415));

    rcmik::VectorX q0(model.num_joints());
    q0 << 0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0;  // rad
    rcmik::Data data(model);
    rcmik::ForwardKinematics(model, data, q0);
    rcmik::Pose target = data.X_BF[model.tip_frame()];
    target.translation().z() -= 0.005;  // m

    rcmik::SolverSettings settings;  // rcmik's defaults (Table I mapped)
    settings.max_time_ms = 1000.0;
    std::unique_ptr<rcmik::IkSolver> solver = rcmik::CreateSolver("hqp");
    solver->Setup(model, rcm, settings);
    rcmik::SolveResult result;
    solver->Solve(target, q0, result);

    std::printf("solver %s: %s after %d iterations\n", std::string(solver->name()).c_str(),
                std::string(rcmik::ToString(result.status)).c_str(), result.iterations);
    std::printf("pose error %.3e, RCM error %.3e m, manipulability %.4f\n", result.pose_error,
                result.rcm_error, result.manipulability);
    return result.status == rcmik::SolveStatus::kConverged ? 0 : 1;
  } catch (const rcmik::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
