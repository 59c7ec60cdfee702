// KKT residuals and infeasibility certificates of QP solutions, in the
// multiplier convention of rcmik/solvers/qp/qp_problem.h.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "rcmik/solvers/qp/qp_problem.h"

namespace rcmik::testing {

// Relative KKT measures (dimensionless; see qp_kkt.cc for the scalings).
struct KktResiduals {
  double stationarity = 0;     // ||H x + g + A^T y_A + y_b||_inf / scale
  double primal = 0;           // max violation / (1 + |bound|), rows per unit ||a_i||
  double dual_sign = 0;        // multiplier mass on a side that is open / scale
  double complementarity = 0;  // max |y_i| * gap_i / (scale * (1 + ||x||_inf))
};

// Accepted residuals, per measure.
struct KktTolerances {
  double stationarity = 1e-8;
  double primal = 1e-8;
  double dual_sign = 1e-8;
  double complementarity = 1e-8;
};

KktResiduals ComputeKkt(const QpProblem& problem, const QpSolution& solution);

// Success iff every residual is within tolerance; the failure message prints
// all residuals, the description, x and the multipliers.
::testing::AssertionResult SatisfiesKkt(const QpProblem& problem, const QpSolution& solution,
                                        const KktTolerances& tolerances,
                                        const std::string& description);

// Success iff solution's multipliers form a Farkas certificate of
// infeasibility: A^T y_A + y_b = 0 (relative residual <= residual_tolerance)
// and sum(max(-y,0) lo - max(y,0) up) > value_tolerance * scale, using only
// finite sides.
::testing::AssertionResult IsInfeasibilityCertificate(const QpProblem& problem,
                                                      const QpSolution& solution,
                                                      double residual_tolerance,
                                                      double value_tolerance,
                                                      const std::string& description);

// Printable summary of a solution (status, x, multipliers, objective).
std::string Describe(const QpSolution& solution);

}  // namespace rcmik::testing
