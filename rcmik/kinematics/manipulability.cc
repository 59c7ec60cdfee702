#include "rcmik/kinematics/manipulability.h"

#include <cmath>
#include <limits>

namespace rcmik {
namespace {

using RowMajor6X = ManipulabilityWorkspace::RowMajor6X;

// det(J J^T) below this counts as singular: m is not differentiable there.
constexpr double kSingularDeterminant = 1e-300;

// Cholesky A = L L^T of a small symmetric matrix (lower triangle read), with
// loops of compile-time length that the compiler unrolls: Eigen's LLT of a
// fixed 6 x 6 matrix costs about 700 instructions per factorisation here
// (callgrind), several times the arithmetic, and every evaluation of m
// factors one. (An L D L^T without the square roots measured no faster.)
template <int Rows>
struct SmallCholesky {
  double L[Rows][Rows] = {};  // L[i][j], j <= i

  // False where a pivot is not positive (A not positive definite, or NaN).
  bool Factor(const Eigen::Matrix<double, Rows, Rows>& A) {
    for (int j = 0; j < Rows; ++j) {
      double pivot = A(j, j);
      for (int k = 0; k < j; ++k) pivot -= L[j][k] * L[j][k];
      if (!(pivot > 0.0)) return false;
      const double diagonal = std::sqrt(pivot);
      L[j][j] = diagonal;
      const double inverse = 1.0 / diagonal;
      for (int i = j + 1; i < Rows; ++i) {
        double sum = A(i, j);
        for (int k = 0; k < j; ++k) sum -= L[i][k] * L[j][k];
        L[i][j] = sum * inverse;
      }
    }
    return true;
  }
  double DiagonalProduct() const {
    double product = 1.0;
    for (int i = 0; i < Rows; ++i) product *= L[i][i];
    return product;
  }
  // Y = A^-1 Y in place for the n columns of Y (Rows x n, row-major):
  // forward, then back substitution, row by row, each row's update running
  // over the columns (independent, so in SIMD lanes: one column at a time
  // was a chain of dependent divisions, 16 % of the time of hqp on
  // kc2_helix_rcm, perf).
  void SolveColumns(double* Y, Eigen::Index n) const {
    for (int i = 0; i < Rows; ++i) {
      double* yi = Y + i * n;
      for (int k = 0; k < i; ++k) {
        const double l = L[i][k];
        const double* yk = Y + k * n;
        for (Eigen::Index c = 0; c < n; ++c) yi[c] -= l * yk[c];
      }
      const double d = L[i][i];
      for (Eigen::Index c = 0; c < n; ++c) yi[c] /= d;
    }
    for (int i = Rows - 1; i >= 0; --i) {
      double* yi = Y + i * n;
      for (int k = i + 1; k < Rows; ++k) {
        const double l = L[k][i];
        const double* yk = Y + k * n;
        for (Eigen::Index c = 0; c < n; ++c) yi[c] -= l * yk[c];
      }
      const double d = L[i][i];
      for (Eigen::Index c = 0; c < n; ++c) yi[c] /= d;
    }
  }
};

template <int Rows>
double Compute(const Eigen::Ref<const Matrix6X>& J, RowMajor6X* B, Eigen::Ref<VectorX>* gradient) {
  const auto Js = J.topRows<Rows>();
  // A = J J^T as a sum of fixed-size outer products: Eigen's general product
  // kernel (packing, blocking) costs more than the arithmetic at n ~ 10.
  Eigen::Matrix<double, Rows, Rows> A = Eigen::Matrix<double, Rows, Rows>::Zero();
  for (Eigen::Index i = 0; i < Js.cols(); ++i) A.noalias() += Js.col(i) * Js.col(i).transpose();
  // J J^T not finite (a Jacobian of 1e160 m, from a URDF origin of 1e308):
  // m is unknown, not 0 (the failed factorisation read as singular).
  if (!A.allFinite()) {
    if (gradient != nullptr) gradient->setConstant(std::numeric_limits<double>::quiet_NaN());
    return std::numeric_limits<double>::quiet_NaN();
  }
  SmallCholesky<Rows> cholesky;
  double m = 0.0;
  if (cholesky.Factor(A)) m = cholesky.DiagonalProduct();  // sqrt(det A) = prod diag(L)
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
  B->topRows<Rows>() = Js;
  cholesky.SolveColumns(B->data(), n);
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
