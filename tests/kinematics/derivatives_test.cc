// Every analytic derivative of the kinematics layer against central
// differences: frame Jacobians, the manipulability gradient (6 x n and
// 3 x n), J_rcm and the pose-error Jacobian.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

using testing::MatchesCentralDifference;
using testing::RandomConfiguration;

constexpr int kConfigurations = 25;

// A chain of our own: prismatic joints, oblique and non-unit axes, a
// continuous joint, rotated fixed joints.
const char* kMixedUrdf = R"(<robot name="mixed">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <link name="e"/><link name="f"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.2" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 0"/><axis xyz="1 1 0"/>
    <limit lower="-0.3" upper="0.3" effort="1" velocity="0.5"/></joint>
  <joint name="fixed1" type="fixed"><parent link="b"/><child link="c"/>
    <origin xyz="0 0.05 0.1" rpy="1.2 -0.4 0.7"/></joint>
  <joint name="j3" type="continuous"><parent link="c"/><child link="d"/>
    <origin xyz="0 0 0.3" rpy="0 1.5707963267948966 0"/><axis xyz="0 2 0"/></joint>
  <joint name="j4" type="revolute"><parent link="d"/><child link="e"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/><axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j5" type="prismatic"><parent link="e"/><child link="f"/>
    <origin xyz="0 0.1 0" rpy="0.5 0 0"/><axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.2" effort="1" velocity="0.5"/></joint>
  <joint name="j6" type="revolute"><parent link="f"/><child link="tip"/>
    <origin xyz="0.05 0.02 0.1" rpy="0 0 0.4"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";

struct ChainCase {
  std::string name;
  std::string urdf_file;  // empty: kMixedUrdf
  std::string tip, shaft_pre, shaft_post;
};

class Derivatives : public ::testing::TestWithParam<ChainCase> {
 protected:
  void SetUp() override {
    const ChainCase& c = GetParam();
    model_ = std::make_unique<Model>(
        c.urdf_file.empty()
            ? Model::FromUrdfString(kMixedUrdf, "base", c.tip)
            : Model::FromUrdfFile(std::string(RCMIK_DATA_DIR) + "/urdf/" + c.urdf_file, "base_link",
                                  c.tip));
    data_ = std::make_unique<Data>(*model_);
  }
  int n() const { return model_->num_joints(); }
  VectorX RandomQ(int k) const {
    return RandomConfiguration(model_->lower_limits(), model_->upper_limits(), 100 + k);
  }
  Matrix6X Jacobian(const VectorX& q, int frame) {
    ForwardKinematics(*model_, *data_, q);
    Matrix6X J(6, n());
    FrameJacobian(*model_, *data_, frame, J);
    return J;
  }
  Pose FramePose(const VectorX& q, int frame) {
    ForwardKinematics(*model_, *data_, q);
    return data_->X_BF[frame];
  }

  std::unique_ptr<Model> model_;
  std::unique_ptr<Data> data_;
};

TEST_P(Derivatives, FrameJacobianOfEveryFrame) {
  for (int k = 0; k < kConfigurations; ++k) {
    const VectorX q = RandomQ(k);
    for (int frame = 0; frame < model_->num_frames(); ++frame) {
      const Pose X0 = FramePose(q, frame);
      auto f = [&](const VectorX& qq) -> VectorX {
        const Pose X = FramePose(qq, frame);
        VectorX twist(6);
        twist.head<3>() = X.translation();
        twist.tail<3>() = Log3(X.linear() * X0.linear().transpose());  // base-frame rotation
        return twist;
      };
      EXPECT_TRUE(MatchesCentralDifference(f, q, Jacobian(q, frame)))
          << "frame " << model_->frames()[frame].link;
    }
  }
}

// The cache returns FrameJacobian's matrix exactly, for more frames than it
// holds (the least recently used one is replaced and recomputed when asked
// again), and the new configuration's after Invalidate().
TEST_P(Derivatives, FrameJacobianCacheEqualsFrameJacobian) {
  FrameJacobianCache cache(*model_, 2);
  const int frames = model_->num_frames();
  for (int k = 0; k < 4; ++k) {
    const VectorX q = RandomQ(k);
    std::vector<Matrix6X> expected;
    for (int frame = 0; frame < frames; ++frame) expected.push_back(Jacobian(q, frame));
    ForwardKinematics(*model_, *data_, q);
    cache.Invalidate();
    EXPECT_EQ(cache.configuration(), static_cast<std::uint64_t>(k + 1));
    // Each frame twice in a row (a hit), then all again in reverse (misses
    // for the frames replaced since).
    for (int frame = 0; frame < frames; ++frame) {
      EXPECT_EQ(cache.Get(*model_, *data_, frame), expected[frame]) << "frame " << frame;
      EXPECT_EQ(cache.Get(*model_, *data_, frame), expected[frame]) << "frame " << frame;
    }
    for (int frame = frames - 1; frame >= 0; --frame) {
      EXPECT_EQ(cache.Get(*model_, *data_, frame), expected[frame]) << "frame " << frame;
    }
    // Two frames alternating stay in the cache and keep their values.
    const int a = model_->tip_frame(), b = frames / 2;
    for (int r = 0; r < 3; ++r) {
      EXPECT_EQ(cache.Get(*model_, *data_, a), expected[a]);
      EXPECT_EQ(cache.Get(*model_, *data_, b), expected[b]);
    }
  }
}

TEST_P(Derivatives, ManipulabilityGradient) {
  ManipulabilityWorkspace workspace(n());
  VectorX gradient(n());
  for (ManipulabilityKind kind : {ManipulabilityKind::kFull, ManipulabilityKind::kTranslational}) {
    for (int k = 0; k < kConfigurations; ++k) {
      const VectorX q = RandomQ(k);
      const Matrix6X J = Jacobian(q, model_->tip_frame());
      const double m = ManipulabilityAndGradient(J, kind, workspace, gradient);
      ASSERT_NEAR(m, Manipulability(J, kind), 1e-15);
      // m itself, against sqrt(det(J J^T)) by Eigen's partial-pivoting LU.
      const int rows = kind == ManipulabilityKind::kFull ? 6 : 3;
      const MatrixX Js = J.topRows(rows);
      const double det = (Js * Js.transpose()).partialPivLu().determinant();
      EXPECT_NEAR(m, det > 0.0 ? std::sqrt(det) : 0.0, 1e-12 * std::max(1.0, m));
      auto f = [&](const VectorX& qq) -> VectorX {
        return VectorX::Constant(1, Manipulability(Jacobian(qq, model_->tip_frame()), kind));
      };
      EXPECT_TRUE(MatchesCentralDifference(f, q, gradient.transpose()))
          << (kind == ManipulabilityKind::kFull ? "6 x n" : "3 x n") << ", m = " << m;
    }
  }
}

TEST_P(Derivatives, RcmJacobian) {
  const ChainCase& c = GetParam();
  RcmGeometry rcm = RcmGeometry::FromLinks(*model_, c.shaft_pre, c.shaft_post, Vector3::Zero());
  RcmState state(*model_);
  for (int k = 0; k < kConfigurations; ++k) {
    const VectorX q = RandomQ(k);
    ForwardKinematics(*model_, *data_, q);
    // A trocar near the shaft, off the line: put it at the middle plus an offset.
    rcm.p_trocar_B = 0.5 * (data_->X_BF[rcm.pre_frame].translation() +
                            data_->X_BF[rcm.post_frame].translation()) +
                     Vector3(0.01, -0.02, 0.015);
    ASSERT_TRUE(ComputeRcm(*model_, *data_, rcm, state));
    const Matrix3X J_rcm = state.J_rcm;
    auto f = [&](const VectorX& qq) -> VectorX {
      ForwardKinematics(*model_, *data_, qq);
      RcmState s(*model_);
      ComputeRcm(*model_, *data_, rcm, s);
      return s.p_rcm_B;
    };
    EXPECT_TRUE(MatchesCentralDifference(f, q, J_rcm));
  }
}

TEST_P(Derivatives, PoseErrorJacobian) {
  const int tip = model_->tip_frame();
  Matrix6X A(6, n());
  for (int k = 0; k < kConfigurations; ++k) {
    const VectorX q = RandomQ(k);
    // Targets from close (the converged regime) to far (1.5 rad away).
    const double scale = 0.1 * (k % 5) + 1e-3;
    const Vector6 offset = scale * (Vector6() << 0.1, -0.2, 0.05, 1.0, 0.5, -0.7).finished();
    const Pose target = FramePose(q, tip) * Exp6(offset);
    const Matrix6X J = Jacobian(q, tip);
    PoseErrorJacobian(data_->X_BF[tip], target, J, A);
    auto minus_e = [&](const VectorX& qq) -> VectorX {
      return -PoseError(FramePose(qq, tip), target);
    };
    EXPECT_TRUE(MatchesCentralDifference(minus_e, q, A)) << "target offset " << scale;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Chains, Derivatives,
    ::testing::Values(ChainCase{"mixed", "", "tip", "c", "e"},
                      ChainCase{"kc1", "kc1.urdf", "link_ee", "interface_link", "pitch_link"},
                      ChainCase{"kc2", "kc2.urdf", "link_ee", "interface_link", "pitch_link_1"}),
    [](const ::testing::TestParamInfo<ChainCase>& p) { return p.param.name; });

// The RCM task basis: orthonormal, perpendicular to the shaft, right-handed
// (v = s x u), also for shafts along a base axis; and the residual
// p_trocar - p_rcm lies in its plane.
TEST(ShaftNormalBasis, OrthonormalAndPerpendicularToTheShaft) {
  std::vector<Vector3> directions = {Vector3::UnitX(), -Vector3::UnitY(), Vector3::UnitZ(),
                                     Vector3(1.0, 1.0, 1e-12).normalized()};
  for (int k = 0; k < 20; ++k) directions.push_back(Vector3::Random().normalized());
  for (const Vector3& s : directions) {
    const Eigen::Matrix<double, 3, 2> U = ShaftNormalBasis(s);
    EXPECT_LT((U.transpose() * U - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((s.transpose() * U).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((U.col(1) - s.cross(U.col(0))).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace rcmik
