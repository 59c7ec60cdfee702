#include "rcmik/solvers/qp/equality_qp.h"

#include <cmath>

#include "rcmik/solvers/qp/dense_cholesky.h"

namespace rcmik {
void EqualityQpShortcut::Setup(int num_variables, int num_constraints) {
  const int n = num_variables;
  const int m = num_constraints;
  L_.setZero(n, n);
  Y_.setZero(n, m);
  S_.setZero(m, m);
  z_.setZero(n);
  y_.setZero(m);
  column_norm_.setZero(m);
  rows_.setZero(m);
}

bool EqualityQpShortcut::Solve(const QpProblem& problem, QpSolution& solution) {
  const int n = problem.num_variables();
  const int m = problem.num_constraints();
  if (Y_.rows() != n || Y_.cols() != m) Setup(n, m);
  if ((problem.lb.array() == problem.ub.array()).any()) return false;

  int m_eq = 0;
  for (int i = 0; i < m; ++i) {
    if (problem.lbA[i] == problem.ubA[i]) rows_[m_eq++] = i;
  }
  // H = L L^T from its lower triangle (as GoldfarbIdnaniSolver reads it),
  // with that solver's positive-definiteness test: a near-singular H is left
  // to it and its message.
  for (int j = 0; j < n; ++j) {
    const double* h = &problem.H(0, j);
    double* l = &L_(0, j);
    for (int i = j; i < n; ++i) l[i] = h[i];
  }
  const double h_max = problem.H.diagonal().maxCoeff();
  if (!(h_max > 0.0) || !CholeskyInPlace(L_, n, kPositiveDefiniteTolerance * h_max)) return false;

  for (int j = 0; j < m_eq; ++j) {
    Y_.col(j) = problem.A.row(rows_[j]).transpose();
    ForwardSubstitute(L_, n, &Y_(0, j));
  }
  z_ = problem.g;
  ForwardSubstitute(L_, n, z_.data());

  if (m_eq > 0) {
    // S = Y^T Y (lower triangle) and its Cholesky factor in place: the
    // factor's diagonal is the part of each column of Y outside the span of
    // the previous ones.
    for (int j = 0; j < m_eq; ++j) {
      for (int i = j; i < m_eq; ++i) S_(i, j) = Y_.col(i).dot(Y_.col(j));
      column_norm_[j] = std::sqrt(S_(j, j));
    }
    if (!CholeskyInPlace(S_, m_eq, 0.0)) return false;
    for (int j = 0; j < m_eq; ++j) {
      if (!(S_(j, j) >= kIndependenceTolerance * column_norm_[j])) return false;
    }
    // (Y^T Y) y = -(d + Y^T z)
    for (int j = 0; j < m_eq; ++j) y_[j] = -problem.lbA[rows_[j]] - Y_.col(j).dot(z_);
    ForwardSubstitute(S_, m_eq, y_.data());
    BackSubstitute(S_, m_eq, y_.data());
    for (int j = 0; j < m_eq; ++j) z_ += y_[j] * Y_.col(j);
  }
  // x = -L^-T (z + Y y)
  solution.Resize(n, m);
  solution.x = -z_;
  BackSubstitute(L_, n, solution.x.data());
  const VectorX& x = solution.x;
  if (!x.allFinite()) return false;

  // Every inequality side must hold: then x is the QP's optimum.
  for (int i = 0; i < n; ++i) {
    if (x[i] < problem.lb[i] - kFeasibilityTolerance ||
        x[i] > problem.ub[i] + kFeasibilityTolerance) {
      return false;
    }
  }
  for (int i = 0; i < m; ++i) {
    if (problem.lbA[i] == problem.ubA[i]) continue;
    const auto a = problem.A.row(i);
    const double ax = a.dot(x);
    const double tolerance = kFeasibilityTolerance * a.norm();
    if (ax < problem.lbA[i] - tolerance || ax > problem.ubA[i] + tolerance) return false;
  }

  solution.bound_multipliers.setZero();
  solution.constraint_multipliers.setZero();
  double d_dot_y = 0.0;
  for (int j = 0; j < m_eq; ++j) {
    solution.constraint_multipliers[rows_[j]] = y_[j];
    d_dot_y += problem.lbA[rows_[j]] * y_[j];
  }
  solution.status = QpStatus::kOptimal;
  solution.iterations = 0;
  // x^T H x = -x^T (g + C^T y) = -g.x - d.y by the KKT conditions.
  solution.objective = 0.5 * problem.g.dot(x) - 0.5 * d_dot_y;
  solution.has_certificate = false;
  return true;
}

}  // namespace rcmik
