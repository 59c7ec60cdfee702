#include "rcmik/solvers/qp/goldfarb_idnani.h"

#include <algorithm>
#include <cmath>

#include "rcmik/solvers/qp/dense_cholesky.h"

namespace rcmik {
namespace {

constexpr double kInf = kQpInfinity;

// State of a constraint (bound or row) during a solve.
constexpr std::int8_t kFree = 0;
constexpr std::int8_t kRedundant = 2;  // dependent consistent equality or zero row
constexpr std::int8_t kDeferred = 3;   // dependent equality, checked after the batch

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

// Bottom-up chain on columns first..last of M (col-major, leading dim ld):
// for j = last..first+1, columns (j-1, j) <- (c_j col_{j-1} + s_j col_j,
// c_j col_j - s_j col_{j-1}). Each row block stays in registers.
template <int kRows>
struct UpwardChainBlock {
  static void Run(double* M, int ld, int row, int first, int last, const double* c,
                  const double* s) {
    using Block = Eigen::Array<double, kRows, 1>;
    Block carry = Eigen::Map<const Block>(M + static_cast<std::ptrdiff_t>(last) * ld + row);
    for (int j = last; j > first; --j) {
      const Block left = Eigen::Map<const Block>(M + static_cast<std::ptrdiff_t>(j - 1) * ld + row);
      Eigen::Map<Block>(M + static_cast<std::ptrdiff_t>(j) * ld + row) = c[j] * carry - s[j] * left;
      carry = c[j] * left + s[j] * carry;
    }
    Eigen::Map<Block>(M + static_cast<std::ptrdiff_t>(first) * ld + row) = carry;
  }
};

// Top-down chain on columns first..last: for j = first..last-1, columns
// (j, j+1) <- (c_j col_j + s_j col_{j+1}, c_j col_{j+1} - s_j col_j).
template <int kRows>
struct DownwardChainBlock {
  static void Run(double* M, int ld, int row, int first, int last, const double* c,
                  const double* s) {
    using Block = Eigen::Array<double, kRows, 1>;
    Block carry = Eigen::Map<const Block>(M + static_cast<std::ptrdiff_t>(first) * ld + row);
    for (int j = first; j < last; ++j) {
      const Block right =
          Eigen::Map<const Block>(M + static_cast<std::ptrdiff_t>(j + 1) * ld + row);
      Eigen::Map<Block>(M + static_cast<std::ptrdiff_t>(j) * ld + row) =
          c[j] * carry + s[j] * right;
      carry = c[j] * right - s[j] * carry;
    }
    Eigen::Map<Block>(M + static_cast<std::ptrdiff_t>(last) * ld + row) = carry;
  }
};

// Runs Kernel<rows> for 1 <= rows <= R (one block: a chain over up to 24
// rows is one pass with up to six independent carries per rotation).
template <template <int> class Kernel, int R = 24>
void RunBlock(int rows, double* M, int ld, int row, int first, int last, const double* c,
              const double* s) {
  if constexpr (R > 0) {
    if (rows == R) {
      Kernel<R>::Run(M, ld, row, first, last, c, s);
    } else {
      RunBlock<Kernel, R - 1>(rows, M, ld, row, first, last, c, s);
    }
  }
}

// Applies a chain to the first rows of M: blocks of 16 rows (four
// independent carries per rotation hide the latency) while more than 24
// remain, then the rest in one block.
template <template <int> class Kernel>
void ApplyChain(MatrixX& M, int rows, int first, int last, const VectorX& c, const VectorX& s) {
  const int ld = static_cast<int>(M.rows());
  double* data = M.data();
  int row = 0;
  for (; rows - row > 24; row += 16) {
    Kernel<16>::Run(data, ld, row, first, last, c.data(), s.data());
  }
  RunBlock<Kernel>(rows - row, data, ld, row, first, last, c.data(), s.data());
}

void UpwardChain(MatrixX& M, int first, int last, const VectorX& c, const VectorX& s) {
  ApplyChain<UpwardChainBlock>(M, static_cast<int>(M.rows()), first, last, c, s);
}

void DownwardChain(MatrixX& M, int first, int last, const VectorX& c, const VectorX& s) {
  ApplyChain<DownwardChainBlock>(M, static_cast<int>(M.rows()), first, last, c, s);
}

}  // namespace

GoldfarbIdnaniSolver::GoldfarbIdnaniSolver(const Options& options) : options_(options) {}

void GoldfarbIdnaniSolver::Setup(int num_variables, int num_constraints) {
  const int n = std::max(num_variables, 0);
  const int m = std::max(num_constraints, 0);
  n_ = n;
  m_ = m;
  L_.setZero(n, n);
  inv_l_diagonal_.setZero(n);
  l_end_.assign(n, n);
  J_start_.setZero(n, n);
  H_previous_.setZero(n, n);
  A_previous_.setZero(m, n);
  hessian_valid_ = false;
  a_valid_ = false;
  active_set_reusable_ = false;
  reuse_count_ = 0;
  J_.setZero(n, n);
  R_.setZero(n, n);
  inv_r_diagonal_.setZero(n);
  inv_row_norm_.setZero(m);
  x_.setZero(n);
  Ax_.setZero(m);
  u_.setZero(n);
  active_id_.assign(n, -1);
  active_side_.assign(n, 0);
  is_equality_active_.assign(n, 0);
  state_.assign(n + m, kFree);
  penalty_.setZero(n + m);
  violation_.setZero(n + m);
  zero_row_.assign(m, 0);
  is_equality_.assign(n + m, 0);
  d_.setZero(n);
  z_.setZero(n);
  r_.setZero(n);
  Az_.setZero(m);
  w_.setZero(n);
  rotation_c_.setZero(n);
  rotation_s_.setZero(n);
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
  num_active_ = 0;  // q_ is kept: Start::kReuse continues from the previous active set
  previous_count_valid_ = previous_count_;
  previous_count_ = -1;
  const bool active_set_reusable = active_set_reusable_;
  active_set_reusable_ = false;
  statistics_ = Statistics{};

  auto fail = [&](QpStatus status) {
    solution.status = status;
    problem_ = nullptr;
    return status;
  };
  if (!CheckInputs(problem)) return fail(input_status_);
  // Inverse row norms of A (kept while A is unchanged); zero rows are either
  // always satisfied (ignored) or prove infeasibility.
  const bool reuse = options_.reuse_factorization;
  const bool same_a = reuse && a_valid_ && problem.A.rows() == A_previous_.rows() &&
                      problem.A.cols() == A_previous_.cols() && problem.A == A_previous_;
  if (!same_a) {
    a_valid_ = false;
    Az_.setZero();
    for (int j = 0; j < n; ++j) Az_ += problem.A.col(j).cwiseAbs2();
    // Vectorised square roots and divisions; a zero row gets 1 below.
    inv_row_norm_ = Az_.cwiseSqrt().cwiseInverse();
  }
  const double tol = options_.feasibility_tolerance;
  for (int i = 0; i < m; ++i) {
    if (!same_a) {
      const double norm2 = Az_(i);
      if (!std::isfinite(norm2)) {
        message_ = "bad input: A has a non-finite entry (or a row norm overflows)";
        return fail(QpStatus::kNumericalError);
      }
      zero_row_[i] = norm2 == 0.0;
      if (norm2 == 0.0) inv_row_norm_(i) = 1.0;
    }
    if (zero_row_[i] && (problem.lbA(i) > tol || problem.ubA(i) < -tol)) {
      solution.constraint_multipliers(i) = problem.lbA(i) > tol ? -1.0 : 1.0;
      solution.has_certificate = true;
      message_ = "infeasible: a zero row of A has bounds excluding 0";
      return fail(QpStatus::kInfeasible);
    }
  }
  if (!same_a && reuse) {
    A_previous_ = problem.A;
    a_valid_ = true;
  }
  // Cholesky of H and L^-T, kept while the lower triangle of H is unchanged.
  bool same_h = reuse && hessian_valid_;
  for (int j = 0; j < n && same_h; ++j) {
    same_h = problem.H.col(j).tail(n - j) == H_previous_.col(j).tail(n - j);
  }
  statistics_.reused_hessian = same_h;
  if (!same_h) {
    hessian_valid_ = false;
    if (!FactorizeHessian(problem)) return fail(QpStatus::kNumericalError);
    InvertFactor();
    if (reuse) {
      H_previous_.triangularView<Eigen::Lower>() = problem.H;
      hessian_valid_ = true;
    }
  }

  const bool warm = options_.warm_start && previous_count_valid_ >= 0;
  Start start = warm ? Start::kWarm : Start::kCold;
  if (warm && active_set_reusable && same_a && same_h && reuse_count_ < kMaxFactorizationReuses) {
    // The previous final factorisation holds if the same sides are equalities.
    bool same_pattern = true;
    for (int j = 0; j < n && same_pattern; ++j) {
      same_pattern = (problem.lb(j) == problem.ub(j)) == (is_equality_[j] != 0);
    }
    for (int i = 0; i < m && same_pattern; ++i) {
      same_pattern = (problem.lbA(i) == problem.ubA(i)) == (is_equality_[n + i] != 0);
    }
    if (same_pattern) start = Start::kReuse;
  }
  reuse_count_ = start == Start::kReuse ? reuse_count_ + 1 : 0;
  statistics_.reused_active_set = start == Start::kReuse;
  bool warm_failed = false;
  int iterations = 0;
  QpStatus status = SolveOnce(solution, start, warm_failed, iterations);
  if (warm &&
      (warm_failed || status == QpStatus::kNumericalError || status == QpStatus::kMaxIterations)) {
    statistics_.retried_cold = true;
    reuse_count_ = 0;
    status = SolveOnce(solution, Start::kCold, warm_failed, iterations);
  }
  solution.status = status;
  solution.iterations = iterations;
  if (status != QpStatus::kInfeasible) {
    if (stale_leading_ > 0) RefreshLeadingMultipliers(stale_leading_);
    FillSolution(problem, solution);
  }

  // Remember the active inequality sides for the next warm start.
  if (status == QpStatus::kOptimal) {
    previous_count_ = 0;
    for (int j = 0; j < q_; ++j) {
      if (is_equality_active_[j]) continue;
      previous_id_[previous_count_] = active_id_[j];
      previous_side_[previous_count_] = active_side_[j];
      ++previous_count_;
    }
    active_set_reusable_ = reuse && num_redundant_ == 0;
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
  if (!problem.g.allFinite()) {
    message_ = "bad input: g has a non-finite entry";
    return false;
  }
  // !(lo <= up) is true for NaN as well as for crossed bounds.
  auto check = [&](double lo, double up, const char* crossed) {
    if (lo <= up && lo != kInf && up != -kInf) return true;
    if (std::isnan(lo) || std::isnan(up)) {
      message_ = "bad input: a bound is NaN";
    } else {
      input_status_ = QpStatus::kInfeasible;
      message_ = crossed;
    }
    return false;
  };
  for (int j = 0; j < n; ++j) {
    if (!check(problem.lb(j), problem.ub(j),
               "infeasible: some lb > ub (or an infinite bound on the wrong side)")) {
      return false;
    }
  }
  for (int i = 0; i < m; ++i) {
    if (!check(problem.lbA(i), problem.ubA(i),
               "infeasible: some lbA > ubA (or an infinite bound on the wrong side)")) {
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
  const double min_pivot = options_.positive_definite_tolerance * max_diagonal;
  // Lower Cholesky H = L L^T (dense_cholesky.h; block-diagonal IK Hessians
  // cost their joint block only). Non-finite entries make a pivot NaN or -inf
  // and fail the test.
  for (int j = 0; j < n; ++j) L_.col(j).tail(n - j) = H.col(j).tail(n - j);
  const bool ok = max_diagonal > 0.0 && std::isfinite(max_diagonal) &&
                  CholeskyInPlace(L_, n, min_pivot, l_end_.data());
  if (ok) inv_l_diagonal_ = L_.diagonal().cwiseInverse();
  if (!ok) {
    bool finite = true;
    for (int j = 0; j < n; ++j) finite = finite && H.col(j).tail(n - j).allFinite();
    message_ = finite
                   ? "H is not positive definite: Cholesky pivot below positive_definite_tolerance"
                   : "bad input: H has a non-finite entry";
  }
  return ok;
}

void GoldfarbIdnaniSolver::InvertFactor() {
  const int n = n_;
  // J = L^-T (upper triangular) from L J^T = I:
  //   J(0:k, k) = -sum_{i<k} L(k, i) J(0:i, i) / L(k, k),  J(k, k) = 1 / L(k, k),
  // right-looking: once column i is final it is added to the columns k with
  // L(k, i) != 0, which can only be the rows below l_end_[i] (block-diagonal
  // H: L and J keep the zeros, and their columns are not scanned). The
  // strict lower triangle is zero from Setup and never written.
  for (int k = 1; k < n; ++k) {
    double* __restrict__ jk = J_start_.col(k).data();
    for (int r = 0; r < k; ++r) jk[r] = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    double* __restrict__ ji = J_start_.col(i).data();
    ji[i] = inv_l_diagonal_(i);
    const double* __restrict__ li = L_.col(i).data();
    for (int k = i + 1; k < l_end_[i]; ++k) {
      const double f = -inv_l_diagonal_(k) * li[k];
      if (f == 0.0) continue;
      double* __restrict__ jk = J_start_.col(k).data();
      for (int r = 0; r <= i; ++r) jk[r] += f * ji[r];
    }
  }
}

void GoldfarbIdnaniSolver::StartUnconstrained() {
  const QpProblem& problem = *problem_;
  const int n = n_;
  const int m = m_;
  num_redundant_ = 0;
  J_ = J_start_;  // rotations fill the strict lower triangle later
  // x = -H^-1 g = -J (J^T g).
  w_.noalias() = J_.triangularView<Eigen::Upper>().transpose() * problem.g;
  x_.noalias() = J_.triangularView<Eigen::Upper>() * w_;
  x_ = -x_;

  // R_ needs no reset: every entry read is written when its column is added.
  u_.setZero();
  q_ = 0;
  for (int j = 0; j < n; ++j) {
    SetState(j, kFree);
    is_equality_[j] = problem.lb(j) == problem.ub(j);
  }
  for (int i = 0; i < m; ++i) {
    SetState(n + i, zero_row_[i] ? kRedundant : kFree);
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

void GoldfarbIdnaniSolver::SetState(int id, std::int8_t state) {
  state_[id] = state;
  penalty_(id) = state == kFree ? 0.0 : -kInf;
}

void GoldfarbIdnaniSolver::ComputeJtn(int id, int side) {
  if (id < n_) {
    d_.noalias() = J_.row(id).transpose();
  } else {
    w_.noalias() = problem_->A.row(id - n_).transpose();
    d_.noalias() = J_.transpose() * w_;
  }
  if (side < 0) d_ = -d_;
}

bool GoldfarbIdnaniSolver::IsDependent() const {
  const int free = n_ - q_;
  const double tol = options_.linear_dependence_tolerance;
  const double d2 = free > 0 ? d_.tail(free).squaredNorm() : 0.0;
  const double d1 = q_ > 0 ? d_.head(q_).squaredNorm() : 0.0;
  return d2 <= tol * tol * (d1 + d2);
}

void GoldfarbIdnaniSolver::BackSolveR(const VectorX& rhs, VectorX& out, int first) const {
  // out = R^-1 rhs on entries first..q-1 (column-oriented back substitution;
  // R is upper triangular, so they do not depend on the entries before first).
  const int q = q_;
  double* __restrict__ o = out.data();
  const double* __restrict__ b = rhs.data();
  const double* __restrict__ inv_diagonal = inv_r_diagonal_.data();
  for (int k = first; k < q; ++k) o[k] = b[k];
  for (int k = q - 1; k >= first; --k) {
    const double* __restrict__ rk = R_.col(k).data();
    const double v = (o[k] *= inv_diagonal[k]);
    if (k - first >= 8) {
      Eigen::Map<VectorX>(o + first, k - first) -=
          v * Eigen::Map<const VectorX>(rk + first, k - first);
    } else {
      for (int i = first; i < k; ++i) o[i] -= v * rk[i];
    }
  }
}

void GoldfarbIdnaniSolver::RefreshLeadingMultipliers(int count) {
  // u(0:count) from stationarity H x + g = N u, i.e. R u = J1^T (H x + g),
  // with u(count:q) known: back substitution on the leading block.
  const int q = q_;
  w_.noalias() = problem_->H.selfadjointView<Eigen::Lower>() * x_;
  w_ += problem_->g;
  for (int k = 0; k < count; ++k) {
    double value = J_.col(k).dot(w_);
    for (int j = count; j < q; ++j) value -= R_(k, j) * u_(j);
    z_(k) = value;
  }
  for (int k = count - 1; k >= 0; --k) {
    double value = z_(k);
    for (int j = k + 1; j < count; ++j) value -= R_(k, j) * u_(j);
    u_(k) = value * inv_r_diagonal_(k);
  }
}

void GoldfarbIdnaniSolver::UpdateAx() {
  if (m_ > 0) Ax_.noalias() = problem_->A * x_;
}

void GoldfarbIdnaniSolver::AppendToFactorization(int id, int side, bool is_equality,
                                                 double multiplier) {
  const int q = q_;
  // Rotations folding d(q+1..last) into d(q), bottom up; then J <- J G.
  // Rotation j maps (d(j-1), h_j) to (h_{j-1}, 0) with h_j = ||d(j..last)||
  // (h_last = d(last), signed); only the sum of squares is carried from one
  // rotation to the next, so the square roots and divisions pipeline.
  int last = n_ - 1;
  while (last > q && d_(last) == 0.0) --last;
  if (last > q) {
    double b = d_(last);
    double sum = b * b;
    for (int j = last; j > q; --j) {
      const double a = d_(j - 1);
      sum += a * a;
      const double h = std::sqrt(sum);
      const double inverse = h > 0.0 ? 1.0 / h : 0.0;
      rotation_c_(j) = h > 0.0 ? a * inverse : 1.0;
      rotation_s_(j) = b * inverse;
      d_(j) = 0.0;
      b = h;
    }
    d_(q) = b;
    UpwardChain(J_, q, last, rotation_c_, rotation_s_);
  }
  double* rq = R_.col(q).data();
  for (int i = 0; i <= q; ++i) rq[i] = d_(i);
  inv_r_diagonal_(q) = 1.0 / d_(q);
  active_id_[q] = id;
  active_side_[q] = side;
  is_equality_active_[q] = is_equality;
  u_(q) = multiplier;
  SetState(id, static_cast<std::int8_t>(side));
  ++q_;
}

void GoldfarbIdnaniSolver::DropActive(int k) {
  const int q = q_;
  SetState(active_id_[k], kFree);
  // Remove column k; R becomes upper Hessenberg from column k on.
  for (int j = k; j < q - 1; ++j) {
    double* dst = R_.col(j).data();
    const double* src = R_.col(j + 1).data();
    for (int i = 0; i <= j + 1; ++i) dst[i] = src[i];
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
    rotation_c_(j) = c;
    rotation_s_(j) = s;
    R_(j, j) = h;
    inv_r_diagonal_(j) = 1.0 / h;
    R_(j + 1, j) = 0.0;
    for (int l = j + 1; l < q - 1; ++l) {
      const double a = R_(j, l);
      const double b = R_(j + 1, l);
      R_(j, l) = c * a + s * b;
      R_(j + 1, l) = c * b - s * a;
    }
    const double a = d_(j);
    const double b = d_(j + 1);
    d_(j) = c * a + s * b;
    d_(j + 1) = c * b - s * a;
  }
  if (k < q - 1) DownwardChain(J_, k, q - 1, rotation_c_, rotation_s_);
  --q_;
}

GoldfarbIdnaniSolver::AddResult GoldfarbIdnaniSolver::AddConstraint(int id, int side,
                                                                    bool is_equality,
                                                                    int& iterations) {
  // Needs Ax_ current on entry; leaves it stale (x moves, the caller updates).
  const int n = n_;
  const double norm = id < n ? 1.0 : 1.0 / inv_row_norm_(id - n);
  double slack = Slack(id, side);  // n_p^T x - b, tracked through the steps
  double multiplier = 0.0;         // multiplier of the side being added
  bool have_d = false;             // d_ is still J^T n_p (kept valid through drops)
  while (true) {
    if (iterations >= options_.max_iterations) return AddResult::kMaxIterations;
    ++iterations;
    if (!have_d) ComputeJtn(id, side);
    have_d = true;
    const int q = q_;
    const int free = n - q;
    const bool dependent = IsDependent();
    // Adding an inequality, r is only computed after the leading equalities
    // (never dropped); their multipliers are refreshed once at the end.
    int first = 0;
    while (!is_equality && first < q && is_equality_active_[first]) ++first;
    BackSolveR(d_, r_, first);
    stale_leading_ = std::max(stale_leading_, first);

    // Partial step: largest dual step keeping active inequality multipliers >= 0.
    double t1 = kInf;
    int drop = -1;
    for (int j = first; j < q; ++j) {
      if (is_equality_active_[j] || !(r_(j) > 0.0)) continue;
      const double t = u_(j) / r_(j);
      if (t < t1) {
        t1 = t;
        drop = j;
      }
    }
    if (dependent) {
      if (is_equality && std::abs(slack) <= options_.feasibility_tolerance * norm) {
        return AddResult::kRedundant;
      }
      if (drop < 0) {
        if (first > 0) BackSolveR(d_, r_, 0);  // the whole certificate
        return AddResult::kInfeasible;
      }
      // Dual-only step, then drop the blocking side.
      u_.segment(first, q - first) -= t1 * r_.segment(first, q - first);
      multiplier += t1;
      statistics_.drops += !is_equality;
      DropActive(drop);
      continue;
    }
    // Full step: the primal step that makes side p active. n_p^T z = ||d2||^2.
    const double d2_norm2 = d_.tail(free).squaredNorm();
    const double t2 = std::max(-slack, 0.0) / d2_norm2;
    const double t = std::min(t1, t2);
    if (!std::isfinite(t)) return AddResult::kNumericalError;
    z_.noalias() = J_.rightCols(free) * d_.tail(free);
    x_ += t * z_;
    slack += t * d2_norm2;
    u_.segment(first, q - first) -= t * r_.segment(first, q - first);
    multiplier += t;
    if (t2 <= t1) {
      AppendToFactorization(id, side, is_equality, multiplier);
      statistics_.additions += !is_equality;
      return AddResult::kAdded;
    }
    statistics_.drops += !is_equality;
    DropActive(drop);
  }
}

int GoldfarbIdnaniSolver::SelectViolated(int& side) const {
  // Largest violation over free sides; penalty_ is -inf for sides that are
  // not free (and open sides give -inf). The violations are computed with
  // array operations (vectorised), then the first largest one is found.
  const QpProblem& problem = *problem_;
  const int n = n_;
  const int m = m_;
  violation_.head(n) =
      (problem.lb - x_).cwiseMax(x_ - problem.ub).array() + penalty_.head(n).array();
  if (m > 0) {
    violation_.tail(m) =
        (problem.lbA - Ax_).cwiseMax(Ax_ - problem.ubA).cwiseProduct(inv_row_norm_) +
        penalty_.tail(m);
  }
  const double worst = violation_.maxCoeff();
  int worst_id = -1;
  if (worst > options_.feasibility_tolerance) {
    const double* v = violation_.data();
    worst_id = 0;
    while (v[worst_id] != worst) ++worst_id;
  }
  if (worst_id >= 0) side = Slack(worst_id, 1) < 0.0 ? 1 : -1;
  return worst_id;
}

bool GoldfarbIdnaniSolver::SolveOnActiveSet(int num_base) {
  // With N^T x = b for the active sides and H^-1 N = J1 R, starting from a
  // base point x_equality_ (stationary for the first num_base sides with
  // multipliers u_equality_):
  //   x = x_b + J1 R^-T (b - N^T x_b),  u = u_b + R^-1 R^-T (b - N^T x_b).
  const int q = q_;
  // N^T x_b from one product A x_b (the rows of A are strided).
  bool any_row = false;
  for (int j = 0; j < q && !any_row; ++j) any_row = active_id_[j] >= n_;
  if (any_row) Az_.noalias() = problem_->A * x_equality_;
  for (int j = 0; j < q; ++j) {
    const int id = active_id_[j];
    const int side = active_side_[j];
    const double value = id < n_ ? x_equality_(id) : Az_(id - n_);
    r_(j) = Bound(id, side) - side * value;
  }
  // w = R^-T r (forward substitution with the columns of R).
  for (int j = 0; j < q; ++j) {
    const double* rj = R_.col(j).data();
    double sum = r_(j);
    for (int i = 0; i < j; ++i) sum -= rj[i] * w_(i);
    w_(j) = sum * inv_r_diagonal_(j);
  }
  x_ = x_equality_;
  if (q > 0) x_.noalias() += J_.leftCols(q) * w_.head(q);
  BackSolveR(w_, r_);
  u_.head(q) = r_.head(q);
  u_.head(num_base) += u_equality_.head(num_base);
  return x_.allFinite() && u_.head(q).allFinite();
}

QpStatus GoldfarbIdnaniSolver::SolveOnce(QpSolution& solution, Start start, bool& warm_failed,
                                         int& iterations) {
  warm_failed = false;
  stale_leading_ = 0;
  const int n = n_;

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

  int num_equalities = 0;  // active equalities (never dropped)
  int num_base = 0;        // leading active sides that x_equality_, u_equality_ are stationary for
  if (start == Start::kReuse) {
    // The previous optimum's J, R and active set, for the new g and bounds:
    // drop the sides that became open, then minimise from x0 = -J J^T g.
    for (int k = q_ - 1; k >= 0; --k) {
      if (is_equality_active_[k]) {
        ++num_equalities;
        continue;
      }
      if (std::isfinite(Bound(active_id_[k], active_side_[k]))) continue;
      if (iterations >= options_.max_iterations) return finish(AddResult::kMaxIterations, -1, 0);
      ++iterations;
      ++statistics_.drops;
      DropActive(k);
    }
    w_.noalias() = J_.transpose() * problem_->g;
    x_equality_.noalias() = J_ * w_;
    x_equality_ = -x_equality_;
  } else {
    const AddResult result = StartWithEqualities(start == Start::kWarm, iterations);
    if (result != AddResult::kAdded) return finish(result, failed_id_, failed_side_);
    num_equalities = q_;
  }
  if (start == Start::kWarm) {
    num_base = equalities_solved_ ? num_equalities : 0;
    x_equality_ = x_;
    u_equality_.head(num_base) = u_.head(num_base);
    for (int k = 0; k < previous_count_valid_ && q_ < n; ++k) {
      const int id = previous_id_[k];
      const int side = previous_side_[k];
      if (state_[id] != kFree || is_equality_[id] || !std::isfinite(Bound(id, side))) continue;
      ComputeJtn(id, side);
      if (IsDependent()) continue;
      AppendToFactorization(id, side, false, 0.0);
      ++statistics_.warm_start_sides;
    }
  }
  if (start != Start::kCold) {
    // Minimise on the active set; drop the most negative inequality
    // multiplier and re-solve until none is negative.
    while (q_ > num_base) {
      if (!SolveOnActiveSet(num_base)) {
        warm_failed = true;
        return QpStatus::kNumericalError;
      }
      int most_negative = -1;
      double lowest = 0.0;
      for (int j = 0; j < q_; ++j) {
        if (!is_equality_active_[j] && u_(j) < lowest) {
          lowest = u_(j);
          most_negative = j;
        }
      }
      if (most_negative < 0) break;
      if (iterations >= options_.max_iterations) return finish(AddResult::kMaxIterations, -1, 0);
      ++iterations;
      ++statistics_.drops;
      DropActive(most_negative);
    }
    if (q_ == num_base) {
      x_ = x_equality_;
      u_.head(num_base) = u_equality_.head(num_base);
    }
  }

  // Dual iteration: add the most violated side until none is violated.
  while (true) {
    UpdateAx();
    int side = 0;
    const int id = SelectViolated(side);
    if (id < 0) break;
    const AddResult result = AddConstraint(id, side, false, iterations);
    if (result != AddResult::kAdded) return finish(result, id, side);
  }
  message_ = "optimal";
  return QpStatus::kOptimal;
}

GoldfarbIdnaniSolver::AddResult GoldfarbIdnaniSolver::StartWithEqualities(bool warm,
                                                                          int& iterations) {
  StartUnconstrained();
  const int n = n_;
  const int num_constraints = n_ + m_;
  failed_id_ = -1;
  failed_side_ = 0;
  // Equalities first, as one batch (they are never dropped): factorise the
  // independent ones, then move x once to the minimiser on their manifold.
  // Dependent ones are deferred: redundant if satisfied there, else added
  // one by one, which proves infeasibility with a certificate.
  int num_deferred = 0;
  for (int id = 0; id < num_constraints; ++id) {
    if (!is_equality_[id] || state_[id] != kFree) continue;
    if (iterations >= options_.max_iterations) return AddResult::kMaxIterations;
    ++iterations;
    ++statistics_.equality_steps;
    ComputeJtn(id, 1);
    if (q_ == n || IsDependent()) {
      SetState(id, kDeferred);
      ++num_deferred;
      continue;
    }
    AppendToFactorization(id, 1, true, 0.0);
  }
  // A warm start solves for equalities and previous sides together (from the
  // unconstrained x, which is a valid base), unless deferred ones need x now.
  equalities_solved_ = q_ > 0 && (!warm || num_deferred > 0);
  if (equalities_solved_) {
    x_equality_ = x_;
    if (!SolveOnActiveSet(0)) return AddResult::kNumericalError;
  }
  for (int id = 0; id < num_constraints && num_deferred > 0; ++id) {
    if (state_[id] != kDeferred) continue;
    --num_deferred;
    SetState(id, kFree);
    UpdateAx();
    const int side = Slack(id, 1) <= 0.0 ? 1 : -1;
    const int before = iterations;
    const AddResult result = AddConstraint(id, side, true, iterations);
    statistics_.equality_steps += iterations - before;
    if (result == AddResult::kRedundant) {
      SetState(id, kRedundant);
      ++num_redundant_;
    } else if (result != AddResult::kAdded) {
      failed_id_ = id;
      failed_side_ = side;
      return result;
    }
  }
  return AddResult::kAdded;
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
  // Entries at rounding level (|r_j| <= 1e-14 max(1, |r|_inf)) are left
  // zero: such dust on a side whose bound is infinite made the certificate
  // "use an open side" (b^T mu = -inf) in the sanitizer build's arithmetic,
  // while N mu = 0 holds to the same rounding without them.
  const double dust = 1e-14 * std::max(1.0, q_ > 0 ? r_.head(q_).lpNorm<Eigen::Infinity>() : 0.0);
  for (int j = 0; j < q_; ++j) {
    if (std::abs(r_(j)) > dust) set(active_id_[j], active_side_[j] * r_(j));
  }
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
  // Objective 1/2 ||L^T x||^2 + g^T x.
  const VectorX& x = solution.x;
  double quadratic = 0.0;
  for (int i = 0; i < n; ++i) {
    const double ltx = L_.col(i).tail(n - i).dot(x.tail(n - i));
    quadratic += ltx * ltx;
  }
  solution.objective = 0.5 * quadratic + problem.g.dot(x);
}

}  // namespace rcmik
