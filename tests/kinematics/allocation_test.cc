// The per-call kinematics path must not touch the heap once Data and the
// workspaces exist. A replaced global operator new counts allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "kinematics/data.h"
#include "kinematics/manipulability.h"
#include "kinematics/rcm.h"
#include "kinematics/se3.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
  Pose target = Pose::Identity();
  target.translation() = Vector3(0.47, -0.02, 0.26);

  const long before = g_allocations.load();
  for (int k = 0; k < 10; ++k) {
    q[k % n] += 0.01;
    ForwardKinematics(model, data, q);
    FrameJacobian(model, data, model.tip_frame(), J);
    ManipulabilityAndGradient(J, ManipulabilityKind::kFull, workspace, gradient);
    ManipulabilityAndGradient(J, ManipulabilityKind::kTranslational, workspace, gradient);
    ComputeRcm(model, data, rcm, rcm_state);
    PoseErrorJacobian(data.X_BF[model.tip_frame()], target, J, A);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace rcmik
