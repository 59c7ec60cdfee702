// The secant (BFGS) model of phase 2 (rcmik/solvers/secant_model.h): the
// secant condition after every update, exact symmetry, positive
// definiteness, the skip of pairs with no concave curvature, no pairing
// across ForgetLastPoint; on log m of a chain, its curvature along a step
// against the central difference of the analytic gradient.
#include "rcmik/solvers/secant_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

// f(q) = -1/2 (q - c)^T H (q - c) with H positive definite: grad f = -H (q - c).
struct ConcaveQuadratic {
  MatrixX H;
  VectorX c;
  VectorX Gradient(const VectorX& q) const { return -H * (q - c); }
};

ConcaveQuadratic MakeQuadratic(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const MatrixX R = MatrixX::NullaryExpr(n, n, [&] { return uniform(rng); });
  // Curvatures spread over four orders, as along and across a ridge of m.
  VectorX d(n);
  for (int i = 0; i < n; ++i) d[i] = std::pow(10.0, 4.0 * i / std::max(1, n - 1) - 2.0);
  const Eigen::HouseholderQR<MatrixX> qr(R);
  const MatrixX Q = qr.householderQ();
  return {Q * d.asDiagonal() * Q.transpose(),
          VectorX::NullaryExpr(n, [&] { return uniform(rng); })};
}

TEST(SecantModel, KeepsTheSecantConditionSymmetryAndDefiniteness) {
  for (int n : {2, 7, 11}) {
    const ConcaveQuadratic f = MakeQuadratic(n, 3 + n);
    SecantModel model;
    model.Resize(n);
    EXPECT_TRUE(model.empty());
    EXPECT_TRUE(model.matrix().isZero(0.0));
    std::mt19937 rng(11);
    std::normal_distribution<double> normal;
    VectorX q = VectorX::Zero(n);
    model.Update(q, f.Gradient(q));
    EXPECT_TRUE(model.empty()) << "one point is no pair";
    for (int k = 0; k < 3 * n; ++k) {
      const VectorX s = 0.1 * VectorX::NullaryExpr(n, [&] { return normal(rng); });
      const VectorX y = f.Gradient(q) - f.Gradient(q + s);  // = H s
      q += s;
      model.Update(q, f.Gradient(q));
      ASSERT_FALSE(model.empty());
      const MatrixX& B = model.matrix();
      EXPECT_LT((B * s - y).norm(), 1e-9 * y.norm()) << "n " << n << " pair " << k;
      EXPECT_TRUE(B.isApprox(B.transpose(), 0.0)) << "n " << n << " pair " << k;
      EXPECT_EQ(Eigen::LLT<MatrixX>(B).info(), Eigen::Success) << "n " << n << " pair " << k;
    }
  }
}

TEST(SecantModel, SkipsPairsWithoutConcaveCurvatureAndAcrossForgetLastPoint) {
  const int n = 5;
  const ConcaveQuadratic f = MakeQuadratic(n, 5);
  SecantModel model;
  model.Resize(n);
  VectorX q = VectorX::Zero(n);
  model.Update(q, f.Gradient(q));
  q[0] = 0.1;
  model.Update(q, f.Gradient(q));
  const MatrixX learnt = model.matrix();
  // f convex along the step (its gradient grows along it): skipped.
  VectorX q_next = q;
  q_next[1] += 0.1;
  VectorX gradient = f.Gradient(q);
  gradient[1] += 1.0;
  model.Update(q_next, gradient);
  EXPECT_EQ(model.matrix(), learnt);
  // Flat along the step: skipped as well.
  q_next[2] += 0.1;
  model.Update(q_next, gradient);
  EXPECT_EQ(model.matrix(), learnt);
  // A new chain of points: its first point pairs with nothing.
  model.ForgetLastPoint();
  model.Update(VectorX::Constant(n, 0.5), f.Gradient(VectorX::Constant(n, 0.5)));
  EXPECT_EQ(model.matrix(), learnt);
  model.Clear();
  EXPECT_TRUE(model.empty());
  EXPECT_TRUE(model.matrix().isZero(0.0));
}

// Along a short step of a real chain, s^T B s is the curvature of -log m
// along s from the analytic gradient (the secant condition), which the
// central difference of that gradient confirms to second order in |s|.
TEST(SecantModel, ModelsTheCurvatureOfLogManipulabilityAlongItsSteps) {
  for (const char* urdf : {"kc2.urdf", "kc1.urdf"}) {
    const Model model =
        Model::FromUrdfFile(std::string(RCMIK_DATA_DIR) + "/urdf/" + urdf, "base_link", "link_ee");
    Data data(model);
    const int n = model.num_joints();
    ManipulabilityWorkspace workspace(n);
    Matrix6X J(6, n);
    auto log_m_gradient = [&](const VectorX& q) {
      ForwardKinematics(model, data, q);
      FrameJacobian(model, data, model.tip_frame(), J);
      VectorX gradient(n);
      const double m = ManipulabilityAndGradient(J, ManipulabilityKind::kFull, workspace, gradient);
      return VectorX(gradient / m);
    };
    int checked = 0;
    for (unsigned seed = 0; seed < 8; ++seed) {
      const VectorX q0 =
          testing::RandomConfiguration(model.lower_limits(), model.upper_limits(), 40 + seed);
      const VectorX direction =
          testing::RandomConfiguration(-VectorX::Ones(n), VectorX::Ones(n), 60 + seed).normalized();
      SecantModel secant;
      secant.Resize(n);
      secant.Update(q0, log_m_gradient(q0));
      const double h = 1e-4;
      const VectorX s = h * direction;
      secant.Update(q0 + s, log_m_gradient(q0 + s));
      // Hess(log m) s by central differences of the gradient at the midpoint.
      const VectorX mid = q0 + 0.5 * s;
      const double step = testing::kFiniteDifferenceStep;
      const VectorX Hs =
          (log_m_gradient(mid + step * direction) - log_m_gradient(mid - step * direction)) / step *
          (0.5 * h);
      const double curvature = -direction.dot(Hs) / h;  // of -log m along the unit direction
      if (secant.empty()) {
        // Skipped: log m is not concave along this direction.
        EXPECT_LT(curvature, 1e-6) << urdf << " seed " << seed;
        continue;
      }
      const double modelled = direction.dot(secant.matrix() * direction);
      EXPECT_NEAR(modelled, curvature, 1e-4 * std::max(1.0, std::abs(curvature)))
          << urdf << " seed " << seed;
      ++checked;
    }
    EXPECT_GE(checked, 2) << urdf << ": too few concave directions to check the model";
  }
}

}  // namespace
}  // namespace rcmik
