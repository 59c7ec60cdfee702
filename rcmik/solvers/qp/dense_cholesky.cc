#include "rcmik/solvers/qp/dense_cholesky.h"

#include <cmath>
#include <cstddef>

namespace rcmik {

bool CholeskyInPlace(MatrixX& M, int k, double min_pivot, int* column_end) {
  const std::ptrdiff_t stride = M.outerStride();
  double* l = M.data();
  for (int j = 0; j < k; ++j) {
    double* __restrict__ lj = l + j * stride;
    const double pivot = lj[j];
    if (!(pivot > min_pivot)) return false;
    const double diagonal = std::sqrt(pivot);
    const double inverse = 1.0 / diagonal;
    lj[j] = diagonal;
    int end = k;  // rows end.. of column j are zero (and stay zero when scaled)
    while (end > j + 1 && lj[end - 1] == 0.0) --end;
    if (column_end != nullptr) column_end[j] = end;
    for (int i = j + 1; i < end; ++i) lj[i] *= inverse;
    for (int c = j + 1; c < end; ++c) {
      const double f = lj[c];
      if (f == 0.0) continue;
      double* __restrict__ lc = l + c * stride;
      for (int i = c; i < end; ++i) lc[i] -= f * lj[i];
    }
  }
  return true;
}

void ForwardSubstitute(const MatrixX& L, int k, double* v) {
  for (int j = 0; j < k; ++j) {
    const double* column = &L(0, j);
    const double x = v[j] / column[j];
    v[j] = x;
    for (int i = j + 1; i < k; ++i) v[i] -= column[i] * x;
  }
}

void BackSubstitute(const MatrixX& L, int k, double* v) {
  for (int j = k - 1; j >= 0; --j) {
    const double* column = &L(0, j);
    double x = v[j];
    for (int i = j + 1; i < k; ++i) x -= column[i] * v[i];
    v[j] = x / column[j];
  }
}

}  // namespace rcmik
