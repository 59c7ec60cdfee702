// SE(3) / SO(3) exponential and logarithm maps and their Jacobians, and the
// end-effector pose error of the paper's eq. 14.
//
// Twists are [linear v; angular w] (rcmik/kinematics/types.h). Log6 returns the
// twist xi with Exp6(xi) = X; |w| is in [0, pi]. Near a rotation of pi the
// axis comes from the symmetric part of R, near the identity from series
// expansions, so both ends are accurate to machine precision.
#pragma once

#include "rcmik/kinematics/types.h"

namespace rcmik {

Matrix3 Skew(const Vector3& v);

// A given direction (a URDF joint axis, a tool axis, a plane normal) as a
// unit vector: false if it is not finite, zero, or of a norm below
// min_norm. The norm is Eigen's stableNorm: the plain one overflows for
// entries near 1e155 and more, and a vector divided by it became zero.
bool UnitDirection(const Vector3& v, double min_norm, Vector3& unit);

// |R^T R - I| (Frobenius) up to which a 3 x 3 matrix is a rotation: the one
// test of scenario orientations, Python targets and IkSolver::Solve's.
inline constexpr double kRotationTolerance = 1e-6;
// |R^T R - I| (Frobenius): how far R is from orthonormal.
double OrthonormalityDefect(const Matrix3& R);
// R is finite, OrthonormalityDefect(R) <= kRotationTolerance and det R > 0.
bool IsRotation(const Matrix3& R);

Vector3 Log3(const Matrix3& R);
Matrix3 Exp3(const Vector3& w);
Vector6 Log6(const Pose& X);
Pose Exp6(const Vector6& xi);

// Jlog3(R): d Log3(R Exp3(dw)) / d dw at dw = 0 (inverse right Jacobian of SO(3)).
Matrix3 Jlog3(const Matrix3& R);
// Jlog6(X): d Log6(X Exp6(d)) / d d at d = 0, d a body twist [v; w].
Matrix6 Jlog6(const Pose& X);

// Pose error (eq. 14), expressed in the end-effector frame E:
//   e = Log6(X_BE^-1 X_BEd)
// The paper writes Log6(X_BEd X_BE^-1), the same relative motion as a spatial
// twist about the base origin (the two differ by the adjoint of X_BE); rcmik
// uses the body form so that the translational part does not depend on where
// the base origin is. |e| is the pose error used as a convergence criterion.
Vector6 PoseError(const Pose& X_BE, const Pose& X_BEd);

// The matching task Jacobian A = -de/dq (6 x n), so that the task row of eq. 14
// reads A qdot ~ K e:  A = Jlog6(X_BEd^-1 X_BE) * [R_BE^T 0; 0 R_BE^T] * J_E,
// J_E the frame Jacobian of E (6 x n, rcmik/kinematics/data.h convention).
void PoseErrorJacobian(const Pose& X_BE, const Pose& X_BEd, const Eigen::Ref<const Matrix6X>& J_E,
                       Eigen::Ref<Matrix6X> A);

}  // namespace rcmik
