#include "tests/support/finite_difference.h"

#include <cmath>
#include <random>
#include <sstream>

namespace rcmik::testing {

MatrixX CentralDifferenceJacobian(const std::function<VectorX(const VectorX&)>& f, const VectorX& x,
                                  double step) {
  const VectorX f0 = f(x);
  MatrixX J(f0.size(), x.size());
  VectorX xp = x, xm = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp[i] = x[i] + step;
    xm[i] = x[i] - step;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * step);
    xp[i] = xm[i] = x[i];
  }
  return J;
}

::testing::AssertionResult MatchesCentralDifference(const std::function<VectorX(const VectorX&)>& f,
                                                    const VectorX& x, const MatrixX& analytic,
                                                    double tolerance, double step) {
  const MatrixX numeric = CentralDifferenceJacobian(f, x, step);
  if (numeric.rows() != analytic.rows() || numeric.cols() != analytic.cols()) {
    return ::testing::AssertionFailure()
           << "size mismatch: analytic " << analytic.rows() << "x" << analytic.cols()
           << ", numeric " << numeric.rows() << "x" << numeric.cols();
  }
  const double error = (numeric - analytic).cwiseAbs().maxCoeff();
  if (std::isfinite(error) && error <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream out;
  out << "largest entry error " << error << " > " << tolerance << "\nanalytic:\n"
      << analytic << "\ncentral difference:\n"
      << numeric;
  return ::testing::AssertionFailure() << out.str();
}

VectorX RandomConfiguration(const VectorX& lower, const VectorX& upper, unsigned seed) {
  std::mt19937 rng(seed);
  VectorX q(lower.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double lo = std::isfinite(lower[i]) ? lower[i] : -M_PI;
    const double hi = std::isfinite(upper[i]) ? upper[i] : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace rcmik::testing
