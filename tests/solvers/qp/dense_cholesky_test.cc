// The small dense Cholesky kernels (rcmik/solvers/qp/dense_cholesky.h) at
// every size of the compile-time kernels (1 to 12) and past it (the
// runtime-size loops, 13 to 30): L L^T = M, the two substitutions solve
// with L and L^T, a failed pivot is reported, and the column ends (the
// runtime path's zero tails) mark zeros of L.
#include "rcmik/solvers/qp/dense_cholesky.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

namespace rcmik {
namespace {

// A random symmetric positive definite matrix in a larger buffer (the
// kernels work on the leading k x k block), condition number ~1e3.
MatrixX RandomSpd(int k, int capacity, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  MatrixX B(k, k);
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) B(i, j) = normal(rng);
  }
  MatrixX M = MatrixX::Constant(capacity, capacity, 7.0);  // outside the block: untouched
  M.topLeftCorner(k, k) = B * B.transpose() + 1e-3 * k * MatrixX::Identity(k, k);
  return M;
}

TEST(DenseCholesky, FactorsAndSolvesAtEverySize) {
  std::mt19937 rng(3);
  for (int k = 1; k <= 30; ++k) {
    for (int with_ends = 0; with_ends < 2; ++with_ends) {
      const MatrixX M = RandomSpd(k, k + 2, rng);
      MatrixX L = M;
      std::vector<int> ends(k, -1);
      ASSERT_TRUE(CholeskyInPlace(L, k, 0.0, with_ends ? ends.data() : nullptr)) << k;
      const MatrixX lower = L.topLeftCorner(k, k).triangularView<Eigen::Lower>();
      const MatrixX A = M.topLeftCorner(k, k);
      EXPECT_LE((lower * lower.transpose() - A).norm(), 1e-12 * A.norm()) << "k = " << k;
      // Only the lower triangle of the block is written.
      EXPECT_EQ(L.row(k).maxCoeff(), 7.0);
      EXPECT_EQ(L(0, k), 7.0);
      for (int j = 0; j < k - 1; ++j) EXPECT_EQ(L(j, j + 1), M(j, j + 1)) << k;

      VectorX b = VectorX::Random(k);
      VectorX x = b;
      ForwardSubstitute(L, k, x.data());
      EXPECT_LE((lower * x - b).norm(), 1e-12 * (1.0 + b.norm() * lower.norm())) << k;
      x = b;
      BackSubstitute(L, k, x.data());
      EXPECT_LE((lower.transpose() * x - b).norm(), 1e-12 * (1.0 + b.norm() * lower.norm())) << k;
      // Both together solve M x = b.
      x = b;
      ForwardSubstitute(L, k, x.data());
      BackSubstitute(L, k, x.data());
      EXPECT_LE((A * x - b).norm(), 1e-10 * (1.0 + b.norm())) << k;
    }
  }
}

TEST(DenseCholesky, ReportsTheFailedPivot) {
  std::mt19937 rng(5);
  for (int k = 1; k <= 16; ++k) {
    MatrixX M = RandomSpd(k, k, rng);
    // Not positive definite: the last pivot is negative.
    M(k - 1, k - 1) = -1.0;
    MatrixX L = M;
    EXPECT_FALSE(CholeskyInPlace(L, k, 0.0)) << k;
    // A pivot not above min_pivot fails too.
    L = RandomSpd(k, k, rng);
    EXPECT_FALSE(CholeskyInPlace(L, k, 1e30)) << k;
    // A NaN entry fails, at every size.
    L = RandomSpd(k, k, rng);
    L(k - 1, 0) = std::numeric_limits<double>::quiet_NaN();
    L(0, k - 1) = L(k - 1, 0);
    EXPECT_FALSE(CholeskyInPlace(L, k, 0.0)) << k;
  }
}

TEST(DenseCholesky, ColumnEndsMarkTheZeroTails) {
  // Block diagonal (an IK Hessian: the joint block, then a diagonal slack
  // block): below each column's end, L is zero.
  for (int k : {6, 12, 24}) {
    MatrixX M = MatrixX::Identity(k, k);
    std::mt19937 rng(k);
    M.topLeftCorner(k / 2, k / 2) = RandomSpd(k / 2, k / 2, rng);
    MatrixX L = M;
    std::vector<int> ends(k, -1);
    ASSERT_TRUE(CholeskyInPlace(L, k, 0.0, ends.data()));
    for (int j = 0; j < k; ++j) {
      EXPECT_GT(ends[j], j);
      EXPECT_LE(ends[j], k);
      if (j < k / 2) {
        EXPECT_LE(ends[j], k / 2) << k << " " << j;
      }
      for (int i = ends[j]; i < k; ++i) EXPECT_EQ(L(i, j), 0.0) << k << " " << i << " " << j;
    }
  }
}

}  // namespace
}  // namespace rcmik
