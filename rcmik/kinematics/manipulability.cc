#include "rcmik/kinematics/manipulability.h"

#include <Eigen/Cholesky>

namespace rcmik {
namespace {

// det(J J^T) below this counts as singular: m is not differentiable there.
constexpr double kSingularDeterminant = 1e-300;

template <int Rows>
double Compute(const Eigen::Ref<const Matrix6X>& J, Matrix6X* B, Eigen::Ref<VectorX>* gradient) {
  const auto Js = J.topRows<Rows>();
  // A = J J^T as a sum of fixed-size outer products: Eigen's general product
  // kernel (packing, blocking) costs more than the arithmetic at n ~ 10.
  Eigen::Matrix<double, Rows, Rows> A = Eigen::Matrix<double, Rows, Rows>::Zero();
  for (Eigen::Index i = 0; i < Js.cols(); ++i) A.noalias() += Js.col(i) * Js.col(i).transpose();
  const Eigen::LLT<Eigen::Matrix<double, Rows, Rows>> llt(A);
  double m = 0.0;
  if (llt.info() == Eigen::Success) {
    m = llt.matrixLLT().diagonal().prod();  // sqrt(det A) = prod diag(L)
  }
  if (gradient == nullptr) return m * m > kSingularDeterminant ? m : 0.0;
  Eigen::Ref<VectorX>& g = *gradient;
  if (!(m * m > kSingularDeterminant)) {
    g.setZero();
    return 0.0;
  }
  // B = A^-1 J; dm/dq_i = m <dJ/dq_i, B>, with the suffix/prefix sums
  //   S_i = sum_{j>=i} v_j x Bv_j + w_j x Bw_j,  P_i = sum_{j<i} Bv_j x w_j,
  //   dm/dq_i = m (w_i . S_i + v_i . P_i)        (see manipulability.h).
  const int n = static_cast<int>(J.cols());
  for (int i = 0; i < n; ++i) B->col(i).head<Rows>() = llt.solve(Js.col(i));
  Vector3 suffix = Vector3::Zero();
  for (int i = n - 1; i >= 0; --i) {
    suffix += J.col(i).head<3>().cross(B->col(i).head<3>());
    if constexpr (Rows == 6) suffix += J.col(i).tail<3>().cross(B->col(i).tail<3>());
    g[i] = J.col(i).tail<3>().dot(suffix);
  }
  Vector3 prefix = Vector3::Zero();
  for (int i = 0; i < n; ++i) {
    g[i] = m * (g[i] + J.col(i).head<3>().dot(prefix));
    prefix += B->col(i).head<3>().cross(J.col(i).tail<3>());
  }
  return m;
}

}  // namespace

ManipulabilityWorkspace::ManipulabilityWorkspace(int num_joints) : B_(6, num_joints) {
  B_.setZero();
}

double Manipulability(const Eigen::Ref<const Matrix6X>& J, ManipulabilityKind kind) {
  return kind == ManipulabilityKind::kFull ? Compute<6>(J, nullptr, nullptr)
                                           : Compute<3>(J, nullptr, nullptr);
}

double ManipulabilityAndGradient(const Eigen::Ref<const Matrix6X>& J, ManipulabilityKind kind,
                                 ManipulabilityWorkspace& workspace, Eigen::Ref<VectorX> gradient) {
  return kind == ManipulabilityKind::kFull ? Compute<6>(J, &workspace.B_, &gradient)
                                           : Compute<3>(J, &workspace.B_, &gradient);
}

}  // namespace rcmik
