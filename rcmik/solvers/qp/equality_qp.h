// The equality-only shortcut of a dense strictly convex QP (qp_problem.h).
//
// It solves the QP with its inequality sides dropped: the KKT system of
//   min 1/2 x^T H x + g^T x  s.t.  C x = d   (the rows with lbA == ubA)
// by the Cholesky factor H = L L^T and the Schur complement of the
// equalities (with Y = L^-1 C^T, z = L^-1 g, the convention of qp_problem.h):
//   (Y^T Y) y = -(d + Y^T z),   x = -L^-T (z + Y y).
// If that x satisfies every bound and inequality side within
// feasibility_tolerance, it is the QP's unique optimum (H is positive definite;
// the multipliers of the inequality sides are zero, so the KKT conditions
// hold) and Solve returns true. Otherwise, or where the shortcut is not
// safe (H not positive definite, an equality bound lb == ub, equality rows
// that are dependent or nearly so), it returns false and the caller solves
// the QP with a full solver (GoldfarbIdnaniSolver).
//
// Why: in differential IK most control cycles have no joint bound or
// inequality active, and this is one Cholesky factorisation and a few
// triangular solves (dense_cholesky.h), where the dual active-set method also forms L^-T and
// adds the equalities one Givens sequence at a time.
//
// Memory: after Setup(n, m), Solve on a problem of those sizes does not
// allocate.
#pragma once

#include "rcmik/solvers/qp/goldfarb_idnani.h"
#include "rcmik/solvers/qp/qp_problem.h"

namespace rcmik {

class EqualityQpShortcut {
 public:
  // A side counts as satisfied when violated by at most this distance
  // (violation / ||row||, the units of x), as in GoldfarbIdnaniSolver.
  static constexpr double kFeasibilityTolerance =
      GoldfarbIdnaniSolver::Options{}.feasibility_tolerance;
  // Equality rows are used only while each one's part outside the span of
  // the previous ones (in the metric of H^-1) is at least this fraction of
  // its length; nearer dependence is left to the full solver, which detects
  // redundant and inconsistent equalities.
  static constexpr double kIndependenceTolerance = 1e-6;
  // H is left to the full solver when a Cholesky pivot L_jj^2 is <= this
  // times its largest diagonal entry, as in GoldfarbIdnaniSolver.
  static constexpr double kPositiveDefiniteTolerance =
      GoldfarbIdnaniSolver::Options{}.positive_definite_tolerance;

  void Setup(int num_variables, int num_constraints);
  // true: `solution` holds the optimum (status kOptimal, iterations 0, the
  // equality rows' multipliers, zero for every other side). false: nothing
  // in `solution` is to be used.
  bool Solve(const QpProblem& problem, QpSolution& solution);

 private:
  MatrixX L_;                    // n x n, the Cholesky factor of H (lower)
  MatrixX Y_;                    // n x m_eq, L^-1 C^T
  MatrixX S_;                    // m_eq x m_eq, Y^T Y, then its Cholesky factor
  VectorX z_, y_, column_norm_;  // n, m_eq, m_eq
  Eigen::VectorXi rows_;         // indices of the equality rows
};

}  // namespace rcmik
