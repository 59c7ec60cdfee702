#include "rcmik/solvers/qp/dense_cholesky.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace rcmik {
namespace {

// The kernels at a compile-time size K <= kMaxFixedSize, fully unrolled: at
// the sizes of the IK solvers' row-space and shortcut systems (2 to 12),
// loops cost more in bounds, counters and SIMD prologues than in
// arithmetic (callgrind: as loops, even at a compile-time size, a 9 x 9
// factorisation took 1.9k instructions). The same operations in the same
// order as the runtime-size kernels; the unrolled dot products of
// BackSubstitute are fused multiply-adds where the vectorised loop
// multiplies first and then adds, so they round differently.
constexpr int kMaxFixedSize = 12;

// Column j's pivot: false if it is not above min_pivot, else L_jj in place
// and its inverse returned in `inverse`.
inline bool TakePivot(double* __restrict__ lj, int j, double min_pivot, double& inverse) {
  const double pivot = lj[j];
  if (!(pivot > min_pivot)) return false;
  const double diagonal = std::sqrt(pivot);
  inverse = 1.0 / diagonal;
  lj[j] = diagonal;
  return true;
}

template <int K>
bool FixedCholesky(double* __restrict__ l, std::ptrdiff_t stride, double min_pivot) {
#pragma GCC unroll 12
  for (int j = 0; j < K; ++j) {
    double* __restrict__ lj = l + j * stride;
    double inverse = 0.0;
    if (!TakePivot(lj, j, min_pivot, inverse)) return false;
#pragma GCC unroll 12
    for (int i = j + 1; i < K; ++i) lj[i] *= inverse;
#pragma GCC unroll 12
    for (int c = j + 1; c < K; ++c) {
      const double f = lj[c];
      double* __restrict__ lc = l + c * stride;
#pragma GCC unroll 12
      for (int i = c; i < K; ++i) lc[i] -= f * lj[i];
    }
  }
  return true;
}

template <int K>
void FixedForward(const double* __restrict__ l, std::ptrdiff_t stride, double* __restrict__ v) {
#pragma GCC unroll 12
  for (int j = 0; j < K; ++j) {
    const double* column = l + j * stride;
    const double x = v[j] / column[j];
    v[j] = x;
#pragma GCC unroll 12
    for (int i = j + 1; i < K; ++i) v[i] -= column[i] * x;
  }
}

template <int K>
void FixedBack(const double* __restrict__ l, std::ptrdiff_t stride, double* __restrict__ v) {
#pragma GCC unroll 12
  for (int j = K - 1; j >= 0; --j) {
    const double* column = l + j * stride;
    double x = v[j];
#pragma GCC unroll 12
    for (int i = j + 1; i < K; ++i) x -= column[i] * v[i];
    v[j] = x / column[j];
  }
}

using CholeskyKernel = bool (*)(double*, std::ptrdiff_t, double);
using SubstituteKernel = void (*)(const double*, std::ptrdiff_t, double*);

template <std::size_t... K>
constexpr std::array<CholeskyKernel, sizeof...(K)> CholeskyKernels(std::index_sequence<K...>) {
  return {&FixedCholesky<static_cast<int>(K)>...};
}
template <std::size_t... K>
constexpr std::array<SubstituteKernel, sizeof...(K)> ForwardKernels(std::index_sequence<K...>) {
  return {&FixedForward<static_cast<int>(K)>...};
}
template <std::size_t... K>
constexpr std::array<SubstituteKernel, sizeof...(K)> BackKernels(std::index_sequence<K...>) {
  return {&FixedBack<static_cast<int>(K)>...};
}

constexpr auto kSizes = std::make_index_sequence<kMaxFixedSize + 1>{};
constexpr auto kCholesky = CholeskyKernels(kSizes);
constexpr auto kForward = ForwardKernels(kSizes);
constexpr auto kBack = BackKernels(kSizes);

}  // namespace

bool CholeskyInPlace(MatrixX& M, int k, double min_pivot, int* column_end) {
  const std::ptrdiff_t stride = M.outerStride();
  double* l = M.data();
  if (column_end == nullptr && k <= kMaxFixedSize) return kCholesky[k](l, stride, min_pivot);
  for (int j = 0; j < k; ++j) {
    double* __restrict__ lj = l + j * stride;
    double inverse = 0.0;
    if (!TakePivot(lj, j, min_pivot, inverse)) return false;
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
  if (k <= kMaxFixedSize) return kForward[k](L.data(), L.outerStride(), v);
  for (int j = 0; j < k; ++j) {
    const double* column = &L(0, j);
    const double x = v[j] / column[j];
    v[j] = x;
    for (int i = j + 1; i < k; ++i) v[i] -= column[i] * x;
  }
}

void BackSubstitute(const MatrixX& L, int k, double* v) {
  if (k <= kMaxFixedSize) return kBack[k](L.data(), L.outerStride(), v);
  for (int j = k - 1; j >= 0; --j) {
    const double* column = &L(0, j);
    double x = v[j];
    for (int i = j + 1; i < k; ++i) x -= column[i] * v[i];
    v[j] = x / column[j];
  }
}

}  // namespace rcmik
