// Yoshikawa's manipulability m(q) = sqrt(det(J J^T)) (paper eq. 8) and its
// exact analytic gradient.
//
// The gradient uses d det(A) = det(A) tr(A^-1 dA) with A = J J^T, so
//   dm/dq_i = m * <dJ/dq_i, A^-1 J>_F,
// and dJ/dq_i of a geometric Jacobian follows from the columns of J alone
// (serial chain, columns in chain order, [linear; angular] rows):
//   i <= j:  dJ_j/dq_i = [w_i x v_j; w_i x w_j]
//   i >  j:  dJ_j/dq_i = [w_j x v_i; 0]
// where v_k, w_k are the linear and angular parts of column k (w_k = 0 for a
// prismatic joint). No finite differences are involved.
#pragma once

#include "rcmik/kinematics/types.h"

namespace rcmik {

enum class ManipulabilityKind {
  kFull,           // 6 x n Jacobian (the paper's m)
  kTranslational,  // 3 x n linear part only
};

// Preallocated scratch space for n joints; no allocation afterwards.
class ManipulabilityWorkspace {
 public:
  explicit ManipulabilityWorkspace(int num_joints);
  // Row-major: the gradient's triangular solves run along its rows.
  using RowMajor6X = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>;

 private:
  friend double ManipulabilityAndGradient(const Eigen::Ref<const Matrix6X>&, ManipulabilityKind,
                                          ManipulabilityWorkspace&, Eigen::Ref<VectorX>);
  RowMajor6X B_;  // A^-1 J (its first 3 rows for kTranslational)
};

// m of a frame Jacobian J (6 x n). Returns 0 when J J^T is singular (e.g. n < rows),
// NaN when it is not finite (overflow); the gradient below is then NaN too.
double Manipulability(const Eigen::Ref<const Matrix6X>& J,
                      ManipulabilityKind kind = ManipulabilityKind::kFull);

// m and its exact gradient dm/dq (n). At a singularity (det(J J^T) <= 0 to
// rounding) m is not differentiable; the gradient is then set to zero.
double ManipulabilityAndGradient(const Eigen::Ref<const Matrix6X>& J, ManipulabilityKind kind,
                                 ManipulabilityWorkspace& workspace, Eigen::Ref<VectorX> gradient);

}  // namespace rcmik
