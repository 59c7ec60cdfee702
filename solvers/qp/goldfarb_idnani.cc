#include "solvers/qp/goldfarb_idnani.h"

#include <algorithm>
#include <cmath>

namespace rcmik {
namespace {

constexpr double kInf = kQpInfinity;

// State of a constraint (bound or row) during a solve.
constexpr std::int8_t kFree = 0;
constexpr std::int8_t kRedundant = 2;  // dependent consistent equality or zero row

// Columns a and b of M <- [c*a + s*b, -s*a + c*b] (M <- M G).
void RotateColumns(MatrixX& M, int a, int b, double c, double s) {
  double* col_a = M.col(a).data();
  double* col_b = M.col(b).data();
  const Eigen::Index rows = M.rows();
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double va = col_a[i];
    const double vb = col_b[i];
    col_a[i] = c * va + s * vb;
    col_b[i] = c * vb - s * va;
  }
}

// Rotation (c, s) with c*a + s*b = h >= 0 and c*b - s*a = 0.
void MakeGivens(double a, double b, double& c, double& s, double& h) {
  h = std::sqrt(a * a + b * b);
  if (h == 0.0) {
    c = 1.0;
    s = 0.0;
  } else {
    c = a / h;
    s = b / h;
  }
}

}  // namespace

GoldfarbIdnaniSolver::GoldfarbIdnaniSolver(const Options& options) : options_(options) {}

void GoldfarbIdnaniSolver::Setup(int num_variables, int num_constraints) {
  const int n = std::max(num_variables, 0);
  const int m = std::max(num_constraints, 0);
  n_ = n;
  m_ = m;
  U_.setZero(n, n);
  J_.setZero(n, n);
  R_.setZero(n, n);
  At_.setZero(n, m);
  row_norm_.setZero(m);
  x_.setZero(n);
  Ax_.setZero(m);
  u_.setZero(n);
  active_id_.assign(n, -1);
  active_side_.assign(n, 0);
  is_equality_active_.assign(n, 0);
  state_.assign(n + m, kFree);
  is_equality_.assign(n + m, 0);
  d_.setZero(n);
  z_.setZero(n);
  r_.setZero(n);
  Az_.setZero(m);
  w_.setZero(n);
  x_equality_.setZero(n);
  u_equality_.setZero(n);
  previous_id_.assign(n, -1);
  previous_side_.assign(n, 0);
  previous_count_ = -1;
  q_ = 0;
  num_active_ = 0;
}

QpStatus GoldfarbIdnaniSolver::Solve(const QpProblem& problem, QpSolution& solution) {
  const int n = problem.num_variables();
  const int m = problem.num_constraints();
  if (n != n_ || m != m_) Setup(n, m);
  solution.Resize(n, m);
  solution.iterations = 0;
  solution.objective = 0.0;
  solution.has_certificate = false;
  solution.x.setZero();
  solution.bound_multipliers.setZero();
  solution.constraint_multipliers.setZero();
  problem_ = &problem;
  num_active_ = 0;

  QpStatus status = QpStatus::kNumericalError;
  if (!CheckInputs(problem)) {
    status = solution.status = input_status_;
    previous_count_ = -1;
    problem_ = nullptr;
    return status;
  }
  At_.noalias() = problem.A.transpose();
  for (int i = 0; i < m; ++i) row_norm_(i) = At_.col(i).norm();
  // A zero row is either always satisfied (ignored) or proves infeasibility.
  for (int i = 0; i < m; ++i) {
    if (row_norm_(i) > 0.0) continue;
    const double tol = options_.feasibility_tolerance;
    if (problem.lbA(i) > tol || problem.ubA(i) < -tol) {
      solution.constraint_multipliers(i) = problem.lbA(i) > tol ? -1.0 : 1.0;
      solution.has_certificate = true;
      solution.status = QpStatus::kInfeasible;
      message_ = "infeasible: a zero row of A has bounds excluding 0";
      previous_count_ = -1;
      problem_ = nullptr;
      return QpStatus::kInfeasible;
    }
  }
  if (!FactorizeHessian(problem)) {
    solution.status = QpStatus::kNumericalError;
    previous_count_ = -1;
    problem_ = nullptr;
    return solution.status;
  }

  const bool warm = options_.warm_start && previous_count_ >= 0;
  bool warm_failed = false;
  int iterations = 0;
  status = SolveOnce(solution, warm, warm_failed, iterations);
  if (warm &&
      (warm_failed || status == QpStatus::kNumericalError || status == QpStatus::kMaxIterations)) {
    status = SolveOnce(solution, false, warm_failed, iterations);
  }
  solution.status = status;
  solution.iterations = iterations;
  if (status != QpStatus::kInfeasible) FillSolution(problem, solution);

  // Remember the active inequality sides for the next warm start.
  previous_count_ = -1;
  if (status == QpStatus::kOptimal) {
    previous_count_ = 0;
    for (int j = 0; j < q_; ++j) {
      if (is_equality_active_[j]) continue;
      previous_id_[previous_count_] = active_id_[j];
      previous_side_[previous_count_] = active_side_[j];
      ++previous_count_;
    }
  }
  num_active_ = q_;
  problem_ = nullptr;
  return status;
}

bool GoldfarbIdnaniSolver::CheckInputs(const QpProblem& problem) {
  const int n = n_;
  const int m = m_;
  input_status_ = QpStatus::kNumericalError;
  if (n == 0) {
    message_ = "bad input: the problem has no variables";
    return false;
  }
  if (problem.H.rows() != n || problem.H.cols() != n || problem.lb.size() != n ||
      problem.ub.size() != n || (m > 0 && problem.A.cols() != n) || problem.lbA.size() != m ||
      problem.ubA.size() != m) {
    message_ = "bad input: field sizes do not match (see QpProblem::Validate)";
    return false;
  }
  if (!problem.H.allFinite() || !problem.g.allFinite() || !problem.A.allFinite()) {
    message_ = "bad input: H, g or A has a non-finite entry";
    return false;
  }
  if (problem.lb.hasNaN() || problem.ub.hasNaN() || problem.lbA.hasNaN() || problem.ubA.hasNaN()) {
    message_ = "bad input: a bound is NaN";
    return false;
  }
  for (int j = 0; j < n; ++j) {
    if (problem.lb(j) > problem.ub(j) || problem.lb(j) == kInf || problem.ub(j) == -kInf) {
      input_status_ = QpStatus::kInfeasible;
      message_ = "infeasible: some lb > ub (or an infinite bound on the wrong side)";
      return false;
    }
  }
  for (int i = 0; i < m; ++i) {
    if (problem.lbA(i) > problem.ubA(i) || problem.lbA(i) == kInf || problem.ubA(i) == -kInf) {
      input_status_ = QpStatus::kInfeasible;
      message_ = "infeasible: some lbA > ubA (or an infinite bound on the wrong side)";
      return false;
    }
  }
  return true;
}

bool GoldfarbIdnaniSolver::FactorizeHessian(const QpProblem& problem) {
  const int n = n_;
  const MatrixX& H = problem.H;
  double max_diagonal = 0.0;
  for (int j = 0; j < n; ++j) max_diagonal = std::max(max_diagonal, H(j, j));
  if (!(max_diagonal > 0.0)) {
    message_ = "H is not positive definite: no positive diagonal entry";
    return false;
  }
  const double min_pivot = options_.positive_definite_tolerance * max_diagonal;
  // Upper Cholesky H = U^T U, column by column (reads the upper triangle).
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) {
      U_(i, j) = (H(i, j) - U_.col(i).head(i).dot(U_.col(j).head(i))) / U_(i, i);
    }
    const double pivot = H(j, j) - U_.col(j).head(j).squaredNorm();
    if (!(pivot > min_pivot)) {
      message_ = "H is not positive definite: Cholesky pivot below positive_definite_tolerance";
      return false;
    }
    U_(j, j) = std::sqrt(pivot);
  }
  return true;
}

void GoldfarbIdnaniSolver::StartUnconstrained() {
  const QpProblem& problem = *problem_;
  const int n = n_;
  const int m = m_;
  // J = U^-1 (upper triangular), column c solves U j = e_c.
  J_.setZero();
  for (int c = 0; c < n; ++c) {
    J_(c, c) = 1.0;
    for (int k = c; k >= 0; --k) {
      J_(k, c) /= U_(k, k);
      J_.col(c).head(k) -= J_(k, c) * U_.col(k).head(k);
    }
  }
  // x = -H^-1 g = -J J^T g.
  for (int i = 0; i < n; ++i) w_(i) = J_.col(i).head(i + 1).dot(problem.g.head(i + 1));
  x_.setZero();
  for (int i = 0; i < n; ++i) x_.head(i + 1) -= w_(i) * J_.col(i).head(i + 1);
  if (m > 0) Ax_.noalias() = At_.transpose() * x_;

  R_.setZero();
  u_.setZero();
  q_ = 0;
  for (int j = 0; j < n; ++j) {
    state_[j] = kFree;
    is_equality_[j] = problem.lb(j) == problem.ub(j);
  }
  for (int i = 0; i < m; ++i) {
    state_[n + i] = row_norm_(i) > 0.0 ? kFree : kRedundant;
    is_equality_[n + i] = problem.lbA(i) == problem.ubA(i);
  }
}

double GoldfarbIdnaniSolver::Bound(int id, int side) const {
  const QpProblem& problem = *problem_;
  if (id < n_) return side > 0 ? problem.lb(id) : -problem.ub(id);
  return side > 0 ? problem.lbA(id - n_) : -problem.ubA(id - n_);
}

double GoldfarbIdnaniSolver::Slack(int id, int side) const {
  const double value = id < n_ ? x_(id) : Ax_(id - n_);
  return side * value - Bound(id, side);
}

void GoldfarbIdnaniSolver::ComputeJtn(int id, int side) {
  if (id < n_) {
    d_.noalias() = J_.row(id).transpose();
  } else {
    d_.noalias() = J_.transpose() * At_.col(id - n_);
  }
  if (side < 0) d_ = -d_;
}

void GoldfarbIdnaniSolver::BackSolveR(const VectorX& rhs, VectorX& out) const {
  // out = R^-1 rhs on the leading q entries.
  const int q = q_;
  out.head(q) = rhs.head(q);
  for (int k = q - 1; k >= 0; --k) {
    out(k) /= R_(k, k);
    out.head(k) -= out(k) * R_.col(k).head(k);
  }
}

void GoldfarbIdnaniSolver::StepPrimal(double t) {
  x_ += t * z_;
  if (m_ > 0) {
    Az_.noalias() = At_.transpose() * z_;
    Ax_ += t * Az_;
  }
}

void GoldfarbIdnaniSolver::AppendToFactorization(int id, int side, bool is_equality,
                                                 double multiplier) {
  const int n = n_;
  const int q = q_;
  // Rotate d(q+1..n-1) into d(q), bottom up, applying each rotation to J.
  for (int j = n - 1; j > q; --j) {
    if (d_(j) == 0.0) continue;
    double c, s, h;
    MakeGivens(d_(j - 1), d_(j), c, s, h);
    d_(j - 1) = h;
    d_(j) = 0.0;
    RotateColumns(J_, j - 1, j, c, s);
  }
  R_.col(q).head(q + 1) = d_.head(q + 1);
  active_id_[q] = id;
  active_side_[q] = side;
  is_equality_active_[q] = is_equality;
  u_(q) = multiplier;
  state_[id] = static_cast<std::int8_t>(side);
  ++q_;
}

void GoldfarbIdnaniSolver::DropActive(int k) {
  const int q = q_;
  state_[active_id_[k]] = kFree;
  // Remove column k; R becomes upper Hessenberg from column k on.
  for (int j = k; j < q - 1; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    active_id_[j] = active_id_[j + 1];
    active_side_[j] = active_side_[j + 1];
    is_equality_active_[j] = is_equality_active_[j + 1];
    u_(j) = u_(j + 1);
  }
  R_.col(q - 1).head(q).setZero();
  u_(q - 1) = 0.0;
  // Restore the triangle with rotations of rows (j, j+1); apply them to J and d.
  for (int j = k; j < q - 1; ++j) {
    double c, s, h;
    MakeGivens(R_(j, j), R_(j + 1, j), c, s, h);
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int l = j + 1; l < q - 1; ++l) {
      const double a = R_(j, l);
      const double b = R_(j + 1, l);
      R_(j, l) = c * a + s * b;
      R_(j + 1, l) = c * b - s * a;
    }
    RotateColumns(J_, j, j + 1, c, s);
    const double a = d_(j);
    const double b = d_(j + 1);
    d_(j) = c * a + s * b;
    d_(j + 1) = c * b - s * a;
  }
  --q_;
}

GoldfarbIdnaniSolver::AddResult GoldfarbIdnaniSolver::AddConstraint(int id, int side,
                                                                    bool is_equality,
                                                                    int& iterations) {
  const int n = n_;
  const double norm = id < n ? 1.0 : row_norm_(id - n);
  const double dependence_tol2 =
      options_.linear_dependence_tolerance * options_.linear_dependence_tolerance;
  double multiplier = 0.0;  // multiplier of the side being added
  bool have_d = false;      // d_ is still J^T n_p (kept valid through drops)
  while (true) {
    if (iterations >= options_.max_iterations) return AddResult::kMaxIterations;
    ++iterations;
    if (!have_d) ComputeJtn(id, side);
    have_d = true;
    const int q = q_;
    const int free = n - q;
    const double d2_norm2 = free > 0 ? d_.tail(free).squaredNorm() : 0.0;
    const bool dependent = d2_norm2 <= dependence_tol2 * d_.squaredNorm();
    BackSolveR(d_, r_);

    // Partial step: largest dual step keeping active inequality multipliers >= 0.
    double t1 = kInf;
    int drop = -1;
    for (int j = 0; j < q; ++j) {
      if (is_equality_active_[j] || !(r_(j) > 0.0)) continue;
      const double t = u_(j) / r_(j);
      if (t < t1) {
        t1 = t;
        drop = j;
      }
    }
    const double slack = Slack(id, side);
    if (dependent) {
      if (is_equality && std::abs(slack) <= options_.feasibility_tolerance * norm) {
        return AddResult::kRedundant;
      }
      if (drop < 0) return AddResult::kInfeasible;
      // Dual-only step, then drop the blocking side.
      u_.head(q) -= t1 * r_.head(q);
      multiplier += t1;
      DropActive(drop);
      continue;
    }
    // Full step: the primal step that makes side p active.
    const double t2 = std::max(-slack, 0.0) / d2_norm2;
    const double t = std::min(t1, t2);
    if (!std::isfinite(t)) return AddResult::kNumericalError;
    z_.noalias() = J_.rightCols(free) * d_.tail(free);
    StepPrimal(t);
    u_.head(q) -= t * r_.head(q);
    multiplier += t;
    if (t2 <= t1) {
      AppendToFactorization(id, side, is_equality, multiplier);
      return AddResult::kAdded;
    }
    DropActive(drop);
  }
}

int GoldfarbIdnaniSolver::SelectViolated(int& side) const {
  const QpProblem& problem = *problem_;
  double worst = options_.feasibility_tolerance;
  int worst_id = -1;
  for (int j = 0; j < n_; ++j) {
    if (state_[j] != kFree) continue;
    const double below = problem.lb(j) - x_(j);
    const double above = x_(j) - problem.ub(j);
    if (below > worst) {
      worst = below;
      worst_id = j;
      side = 1;
    } else if (above > worst) {
      worst = above;
      worst_id = j;
      side = -1;
    }
  }
  for (int i = 0; i < m_; ++i) {
    if (state_[n_ + i] != kFree) continue;
    const double inv_norm = 1.0 / row_norm_(i);
    const double below = (problem.lbA(i) - Ax_(i)) * inv_norm;
    const double above = (Ax_(i) - problem.ubA(i)) * inv_norm;
    if (below > worst) {
      worst = below;
      worst_id = n_ + i;
      side = 1;
    } else if (above > worst) {
      worst = above;
      worst_id = n_ + i;
      side = -1;
    }
  }
  return worst_id;
}

bool GoldfarbIdnaniSolver::SolveOnActiveManifold(int num_equalities) {
  // With N^T x = b for the active sides and H^-1 N = J1 R:
  //   x = x_eq + J1 R^-T (b - N^T x_eq),  u = u_eq + R^-1 R^-T (b - N^T x_eq).
  const int q = q_;
  for (int j = 0; j < q; ++j) {
    const int id = active_id_[j];
    const int side = active_side_[j];
    const double value = id < n_ ? x_equality_(id) : At_.col(id - n_).dot(x_equality_);
    r_(j) = Bound(id, side) - side * value;
  }
  for (int j = 0; j < q; ++j) {
    w_(j) = (r_(j) - R_.col(j).head(j).dot(w_.head(j))) / R_(j, j);
  }
  x_.noalias() = J_.leftCols(q) * w_.head(q);
  x_ += x_equality_;
  BackSolveR(w_, r_);
  u_.head(q) = r_.head(q);
  u_.head(num_equalities) += u_equality_.head(num_equalities);
  if (m_ > 0) Ax_.noalias() = At_.transpose() * x_;
  return x_.allFinite() && u_.head(q).allFinite();
}

QpStatus GoldfarbIdnaniSolver::SolveOnce(QpSolution& solution, bool warm, bool& warm_failed,
                                         int& iterations) {
  warm_failed = false;
  StartUnconstrained();
  const int n = n_;
  const int num_constraints = n_ + m_;

  auto finish = [&](AddResult result, int id, int side) {
    switch (result) {
      case AddResult::kInfeasible:
        FillCertificate(id, side, solution);
        message_ =
            "infeasible: a violated constraint depends on active ones that cannot be dropped";
        return QpStatus::kInfeasible;
      case AddResult::kMaxIterations:
        message_ = "iteration limit reached";
        return QpStatus::kMaxIterations;
      default:
        message_ = "numerical breakdown: non-finite step length";
        return QpStatus::kNumericalError;
    }
  };

  // Equalities first (bounds, then rows); they are never dropped.
  for (int id = 0; id < num_constraints; ++id) {
    if (!is_equality_[id] || state_[id] != kFree) continue;
    const int side = Slack(id, 1) <= 0.0 ? 1 : -1;
    const AddResult result = AddConstraint(id, side, true, iterations);
    if (result == AddResult::kRedundant) {
      state_[id] = kRedundant;
    } else if (result != AddResult::kAdded) {
      return finish(result, id, side);
    }
  }

  if (warm) {
    const int num_equalities = q_;
    x_equality_ = x_;
    u_equality_.head(num_equalities) = u_.head(num_equalities);
    const double dependence_tol2 =
        options_.linear_dependence_tolerance * options_.linear_dependence_tolerance;
    for (int k = 0; k < previous_count_ && q_ < n; ++k) {
      const int id = previous_id_[k];
      const int side = previous_side_[k];
      if (state_[id] != kFree || is_equality_[id] || !std::isfinite(Bound(id, side))) continue;
      ComputeJtn(id, side);
      const int free = n - q_;
      if (d_.tail(free).squaredNorm() <= dependence_tol2 * d_.squaredNorm()) continue;
      AppendToFactorization(id, side, false, 0.0);
    }
    while (q_ > num_equalities) {
      if (!SolveOnActiveManifold(num_equalities)) {
        warm_failed = true;
        return QpStatus::kNumericalError;
      }
      int most_negative = -1;
      double lowest = 0.0;
      for (int j = num_equalities; j < q_; ++j) {
        if (u_(j) < lowest) {
          lowest = u_(j);
          most_negative = j;
        }
      }
      if (most_negative < 0) break;
      if (iterations >= options_.max_iterations) return finish(AddResult::kMaxIterations, -1, 0);
      ++iterations;
      DropActive(most_negative);
    }
    if (q_ == num_equalities) {
      x_ = x_equality_;
      u_.head(num_equalities) = u_equality_.head(num_equalities);
      if (m_ > 0) Ax_.noalias() = At_.transpose() * x_;
    }
  }

  // Dual iteration: add the most violated side until none is violated.
  while (true) {
    int side = 0;
    const int id = SelectViolated(side);
    if (id < 0) break;
    const AddResult result = AddConstraint(id, side, false, iterations);
    if (result != AddResult::kAdded) return finish(result, id, side);
  }
  message_ = "optimal";
  return QpStatus::kOptimal;
}

void GoldfarbIdnaniSolver::FillCertificate(int id, int side, QpSolution& solution) const {
  // The new normal is N r with r <= 0 on active inequalities: mu = (1, -r)
  // satisfies N mu = 0 and b^T mu = -slack > 0 (Farkas). In the public
  // convention y = -side * mu.
  const int n = n_;
  solution.bound_multipliers.setZero();
  solution.constraint_multipliers.setZero();
  auto set = [&](int constraint, double value) {
    if (constraint < n) {
      solution.bound_multipliers(constraint) = value;
    } else {
      solution.constraint_multipliers(constraint - n) = value;
    }
  };
  set(id, -side * 1.0);
  for (int j = 0; j < q_; ++j) set(active_id_[j], active_side_[j] * r_(j));
  solution.x = x_;
  solution.has_certificate = true;
  solution.objective = 0.0;
}

void GoldfarbIdnaniSolver::FillSolution(const QpProblem& problem, QpSolution& solution) const {
  const int n = n_;
  solution.x = x_;
  solution.bound_multipliers.setZero();
  solution.constraint_multipliers.setZero();
  for (int j = 0; j < q_; ++j) {
    const int id = active_id_[j];
    const int side = active_side_[j];
    const double y = -side * u_(j);
    if (id < n) {
      solution.bound_multipliers(id) = y;
      // An active bound holds exactly (removes rounding of order eps).
      if (solution.status == QpStatus::kOptimal) solution.x(id) = side * Bound(id, side);
    } else {
      solution.constraint_multipliers(id - n) = y;
    }
  }
  // Objective 1/2 ||U x||^2 + g^T x.
  const VectorX& x = solution.x;
  double quadratic = 0.0;
  for (int i = 0; i < n; ++i) {
    const double ux = U_.row(i).tail(n - i).dot(x.tail(n - i));
    quadratic += ux * ux;
  }
  solution.objective = 0.5 * quadratic + problem.g.dot(x);
}

}  // namespace rcmik
