#include "rcmik/kinematics/se3.h"

#include <algorithm>
#include <cmath>

namespace rcmik {
namespace {

// Below this rotation angle the closed forms lose digits to cancellation and
// the Taylor series (four terms, truncation < 1e-14 relative) are used.
constexpr double kSeriesAngle = 0.25;
// Above this cos(theta) distance from -1, the axis of Log3 comes from the
// skew part of R; closer to pi, from its symmetric part.
constexpr double kNearPiCos = -0.99;

// c = 1/t^2 - (1 + cos t) / (2 t sin t): the [w]^2 coefficient of the inverse
// SO(3) Jacobians. Written with cot(t/2) so it stays finite at t = pi.
double InverseJacobianCoefficient(double t) {
  const double t2 = t * t;
  if (t < kSeriesAngle) return 1.0 / 12 + t2 * (1.0 / 720 + t2 * (1.0 / 30240 + t2 / 1209600));
  return 1.0 / t2 - std::cos(0.5 * t) / (2.0 * t * std::sin(0.5 * t));
}

// (1 - cos t) / t^2 and (t - sin t) / t^3: the coefficients of V(w) = Jl(w).
double CoefficientA(double t) {
  if (t < 1e-8) return 0.5;
  const double s = std::sin(0.5 * t) / t;
  return 2.0 * s * s;
}
double CoefficientB(double t) {
  const double t2 = t * t;
  if (t < kSeriesAngle) return 1.0 / 6 - t2 * (1.0 / 120 - t2 * (1.0 / 5040 - t2 / 362880));
  return (t - std::sin(t)) / (t2 * t);
}

// Q(rho, phi) of the SE(3) left Jacobian [Jl(phi), Q; 0, Jl(phi)].
Matrix3 Q(const Vector3& rho, const Vector3& phi) {
  const double t = phi.norm();
  const double t2 = t * t;
  double c2, c3;
  if (t < kSeriesAngle) {
    c2 = 1.0 / 24 - t2 * (1.0 / 720 - t2 * (1.0 / 40320 - t2 / 3628800));
    c3 = 1.0 / 120 - t2 * (1.0 / 2520 - t2 * (1.0 / 120960 - t2 / 9979200));
  } else {
    c2 = (t2 + 2.0 * std::cos(t) - 2.0) / (2.0 * t2 * t2);
    c3 = (2.0 * t - 3.0 * std::sin(t) + t * std::cos(t)) / (2.0 * t2 * t2 * t);
  }
  const double c1 = CoefficientB(t);
  const Matrix3 P = Skew(phi), R = Skew(rho);
  const Matrix3 PR = P * R, RP = R * P, PRP = PR * P;
  return 0.5 * R + c1 * (PR + RP + PRP) + c2 * (P * PR + RP * P - 3.0 * PRP) +
         c3 * (PRP * P + P * PRP);
}

// V(w)^-1 = Jl(w)^-1 = I - [w]/2 + c [w]^2.
Matrix3 InverseLeftJacobian3(const Vector3& w) {
  const Matrix3 W = Skew(w);
  return Matrix3::Identity() - 0.5 * W + InverseJacobianCoefficient(w.norm()) * W * W;
}

}  // namespace

Matrix3 Skew(const Vector3& v) {
  Matrix3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

bool UnitDirection(const Vector3& v, double min_norm, Vector3& unit) {
  if (!v.allFinite()) return false;
  const double norm = v.stableNorm();
  if (!(norm > 0.0 && norm >= min_norm)) return false;
  unit = v / norm;
  return true;
}

double OrthonormalityDefect(const Matrix3& R) {
  return (R.transpose() * R - Matrix3::Identity()).norm();
}

bool IsRotation(const Matrix3& R) {
  return R.allFinite() && OrthonormalityDefect(R) <= kRotationTolerance && R.determinant() > 0.0;
}

Vector3 Log3(const Matrix3& R) {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const Vector3 s = 0.5 * Vector3(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double sin_t = s.norm();
  const double t = std::atan2(sin_t, c);
  if (c > kNearPiCos) {
    // s = sin(t) * axis.
    const double factor = sin_t < 1e-12 ? 1.0 + t * t / 6.0 : t / sin_t;
    return factor * s;
  }
  // Near pi: (R + R^T)/2 = cos(t) I + (1 - cos(t)) a a^T.
  const Matrix3 aaT = (0.5 * (R + R.transpose()) - c * Matrix3::Identity()) / (1.0 - c);
  Eigen::Index k;
  aaT.diagonal().maxCoeff(&k);
  Vector3 axis = aaT.col(k) / std::sqrt(aaT(k, k));
  axis.normalize();
  if (axis.dot(s) < 0.0) axis = -axis;
  return t * axis;
}

Matrix3 Exp3(const Vector3& w) {
  const double t = w.norm();
  const double sinc = t < 1e-8 ? 1.0 - t * t / 6.0 : std::sin(t) / t;
  const Matrix3 W = Skew(w);
  return Matrix3::Identity() + sinc * W + CoefficientA(t) * W * W;
}

Vector6 Log6(const Pose& X) {
  const Vector3 w = Log3(X.linear());
  Vector6 xi;
  xi.head<3>() = InverseLeftJacobian3(w) * X.translation();
  xi.tail<3>() = w;
  return xi;
}

Pose Exp6(const Vector6& xi) {
  const Vector3 v = xi.head<3>(), w = xi.tail<3>();
  const double t = w.norm();
  const Matrix3 W = Skew(w);
  const Matrix3 V = Matrix3::Identity() + CoefficientA(t) * W + CoefficientB(t) * W * W;
  Pose X = Pose::Identity();
  X.linear() = Exp3(w);
  X.translation() = V * v;
  return X;
}

Matrix3 Jlog3(const Matrix3& R) {
  // Jr(w)^-1 = Jl(-w)^-1 = I + [w]/2 + c [w]^2.
  return InverseLeftJacobian3(-Log3(R));
}

Matrix6 Jlog6(const Pose& X) {
  // Jr(xi)^-1 = Jl(-xi)^-1 = [Jl3^-1, -Jl3^-1 Q Jl3^-1; 0, Jl3^-1] at -xi.
  const Vector6 xi = Log6(X);
  const Vector3 v = -xi.head<3>(), w = -xi.tail<3>();
  const Matrix3 Jinv = InverseLeftJacobian3(w);
  Matrix6 J;
  J.topLeftCorner<3, 3>() = Jinv;
  J.topRightCorner<3, 3>() = -Jinv * Q(v, w) * Jinv;
  J.bottomLeftCorner<3, 3>().setZero();
  J.bottomRightCorner<3, 3>() = Jinv;
  return J;
}

Vector6 PoseError(const Pose& X_BE, const Pose& X_BEd) { return Log6(X_BE.inverse() * X_BEd); }

void PoseErrorJacobian(const Pose& X_BE, const Pose& X_BEd, const Eigen::Ref<const Matrix6X>& J_E,
                       Eigen::Ref<Matrix6X> A) {
  const Matrix6 Jlog = Jlog6(X_BEd.inverse() * X_BE);
  const Matrix3 R_EB = X_BE.linear().transpose();
  // A = Jlog * blockdiag(R_EB, R_EB) * J_E, without forming the 6 x 6 product.
  Matrix6 M;
  M.leftCols<3>() = Jlog.leftCols<3>() * R_EB;
  M.rightCols<3>() = Jlog.rightCols<3>() * R_EB;
  A.noalias() = M * J_E;
}

}  // namespace rcmik
