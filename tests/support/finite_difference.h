// The one central-difference helper every derivative test uses.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "rcmik/kinematics/types.h"

namespace rcmik::testing {

// Step and tolerance for central differences on functions of O(1) scale:
// truncation error O(h^2) ~ 1e-12, rounding O(eps / h) ~ 1e-10.
inline constexpr double kFiniteDifferenceStep = 1e-6;
inline constexpr double kFiniteDifferenceTolerance = 1e-7;

// Central-difference Jacobian (m x n) of f: R^n -> R^m at x.
MatrixX CentralDifferenceJacobian(const std::function<VectorX(const VectorX&)>& f, const VectorX& x,
                                  double step = kFiniteDifferenceStep);

// Compares an analytic Jacobian with the central difference of f at x.
// Returns a gtest failure that prints both matrices and the largest entry error.
::testing::AssertionResult MatchesCentralDifference(const std::function<VectorX(const VectorX&)>& f,
                                                    const VectorX& x, const MatrixX& analytic,
                                                    double tolerance = kFiniteDifferenceTolerance,
                                                    double step = kFiniteDifferenceStep);

// Uniform random configuration inside finite limits (or [-pi, pi] where infinite).
VectorX RandomConfiguration(const VectorX& lower, const VectorX& upper, unsigned seed);

}  // namespace rcmik::testing
