// The per-call kinematics path must not touch the heap once Data and the
// workspaces exist (operator new and Eigen's malloc are both counted).
#include <gtest/gtest.h>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"
#include "tests/support/allocation_counter.h"

namespace rcmik {
namespace {

TEST(Allocation, KinematicsCallsDoNotAllocate) {
  const Model model =
      Model::FromUrdfFile(std::string(RCMIK_DATA_DIR) + "/urdf/kc2.urdf", "base_link", "link_ee");
  Data data(model);
  const int n = model.num_joints();
  Matrix6X J(6, n), A(6, n);
  VectorX gradient(n), q = VectorX::Constant(n, 0.1);
  ManipulabilityWorkspace workspace(n);
  const RcmGeometry rcm = RcmGeometry::FromLinks(model, "interface_link", "pitch_link_1",
                                                 Vector3(0.406, -0.024, 0.415));
  RcmState rcm_state(model);
  FrameJacobianCache cache(model, 2);
  Pose target = Pose::Identity();
  target.translation() = Vector3(0.47, -0.02, 0.26);

  testing::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    q[k % n] += 0.01;
    ForwardKinematics(model, data, q);
    FrameJacobian(model, data, model.tip_frame(), J);
    cache.Invalidate();
    cache.Get(model, data, model.tip_frame());
    cache.Get(model, data, 0);
    cache.Get(model, data, 1);
    ManipulabilityAndGradient(J, ManipulabilityKind::kFull, workspace, gradient);
    ManipulabilityAndGradient(J, ManipulabilityKind::kTranslational, workspace, gradient);
    ComputeRcm(model, data, rcm, rcm_state);
    PoseErrorJacobian(data.X_BF[model.tip_frame()], target, J, A);
  }
  EXPECT_EQ(counter.Stop(), 0);
}

TEST(Allocation, TheCounterSeesEigenAllocations) {
  if (!testing::CountsMalloc()) GTEST_SKIP() << "malloc is not interposed in this build";
  testing::AllocationCounter counter;
  VectorX v = VectorX::Random(64);
  EXPECT_GE(counter.Stop(), 1) << v.sum();
}

}  // namespace
}  // namespace rcmik
