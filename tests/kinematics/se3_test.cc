#include "rcmik/kinematics/se3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/finite_difference.h"

namespace rcmik {
namespace {

using testing::MatchesCentralDifference;

constexpr double kRoundTripTolerance = 1e-12;
constexpr double kJacobianTolerance = 1e-7;

Vector3 RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Vector3(n(rng), n(rng), n(rng)).normalized();
}

// Rotation angles that exercise every branch: identity, series region, generic, near pi.
const double kAngles[] = {0.0, 1e-9, 1e-5, 0.1,        0.2499,      0.2501,
                          1.0, 2.5,  3.0,  M_PI - 0.2, M_PI - 1e-3, M_PI - 1e-6};

TEST(Se3, Log3Exp3RoundTrip) {
  std::mt19937 rng(1);
  for (double t : kAngles) {
    for (int k = 0; k < 20; ++k) {
      const Vector3 w = t * RandomUnit(rng);
      const Matrix3 R = Exp3(w);
      EXPECT_NEAR((R.transpose() * R - Matrix3::Identity()).norm(), 0.0, kRoundTripTolerance);
      EXPECT_NEAR((Log3(R) - w).norm(), 0.0, t > M_PI - 1e-5 ? 1e-9 : kRoundTripTolerance)
          << "angle " << t << " w " << w.transpose() << " log " << Log3(R).transpose();
    }
  }
}

TEST(Se3, Log3OfExactPiRotationHasAnglePi) {
  for (const Vector3& axis : {Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(1, 1, 1).normalized()}) {
    const Matrix3 R = Eigen::AngleAxisd(M_PI, axis).toRotationMatrix();
    const Vector3 w = Log3(R);
    EXPECT_NEAR(w.norm(), M_PI, 1e-12);
    EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-12);
    EXPECT_NEAR((Exp3(w) - R).norm(), 0.0, 1e-12);
  }
}

TEST(Se3, Log6Exp6RoundTrip) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n;
  for (double t : kAngles) {
    for (int k = 0; k < 20; ++k) {
      Vector6 xi;
      xi.head<3>() = Vector3(n(rng), n(rng), n(rng));
      xi.tail<3>() = t * RandomUnit(rng);
      const Pose X = Exp6(xi);
      const double tolerance = t > M_PI - 1e-5 ? 1e-8 : 1e-11;
      EXPECT_NEAR((Log6(X) - xi).norm(), 0.0, tolerance) << "angle " << t;
      EXPECT_NEAR((Exp6(Log6(X)).matrix() - X.matrix()).norm(), 0.0, 1e-11) << "angle " << t;
    }
  }
}

TEST(Se3, Log6OfPureTranslationIsTheTranslation) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(0.1, -0.2, 0.3);
  const Vector6 xi = Log6(X);
  EXPECT_NEAR((xi.head<3>() - X.translation()).norm(), 0.0, 1e-15);
  EXPECT_EQ(xi.tail<3>().norm(), 0.0);
}

// Jlog3 and Jlog6 are derivatives of Log(X Exp(d)) at d = 0.
TEST(Se3, Jlog3MatchesCentralDifference) {
  std::mt19937 rng(3);
  for (double t : kAngles) {
    if (t > M_PI - 1e-4) continue;  // Log3 is discontinuous at pi: stay 1e-4 away
    const Matrix3 R = Exp3(t * RandomUnit(rng));
    auto f = [&](const VectorX& d) -> VectorX { return Log3(R * Exp3(d)); };
    EXPECT_TRUE(MatchesCentralDifference(f, VectorX::Zero(3), Jlog3(R), kJacobianTolerance))
        << "angle " << t;
  }
}

TEST(Se3, Jlog6MatchesCentralDifference) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n;
  for (double t : kAngles) {
    if (t > M_PI - 1e-4) continue;
    Vector6 xi;
    xi.head<3>() = Vector3(n(rng), n(rng), n(rng));
    xi.tail<3>() = t * RandomUnit(rng);
    const Pose X = Exp6(xi);
    auto f = [&](const VectorX& d) -> VectorX { return Log6(X * Exp6(d)); };
    EXPECT_TRUE(MatchesCentralDifference(f, VectorX::Zero(6), Jlog6(X), 1e-6)) << "angle " << t;
  }
}

TEST(Se3, PoseErrorIsZeroAtTheTargetAndBodyFramed) {
  Pose X = Exp6((Vector6() << 0.3, 0.1, -0.2, 0.4, -0.5, 0.6).finished());
  EXPECT_NEAR(PoseError(X, X).norm(), 0.0, 1e-14);
  // A target displaced along the end-effector's own x axis gives e = (d, 0, 0, 0, 0, 0).
  Pose target = X;
  target.translation() += 0.01 * X.linear().col(0);
  const Vector6 e = PoseError(X, target);
  EXPECT_NEAR((e - (Vector6() << 0.01, 0, 0, 0, 0, 0).finished()).norm(), 0.0, 1e-14);
}

}  // namespace
}  // namespace rcmik
