#include "rcmik/solvers/hqp/hierarchical_qp_solver.h"

#include <algorithm>
#include <cmath>

#include "rcmik/solvers/qp/dense_cholesky.h"

namespace rcmik {
namespace {

bool LeastSquares(const StackTask& t) { return t.task->kind() != TaskKind::kInequality; }

// The piece of a level's solution (SolveEliminated): the sign of its slack.
void PieceOf(const VectorX& slack, Eigen::VectorXi& piece) {
  for (Eigen::Index j = 0; j < slack.size(); ++j) {
    piece[j] = slack[j] > 0.0 ? 1 : (slack[j] < 0.0 ? -1 : 0);
  }
}

// The lower triangle of AddNormalEquations, for R rows known at compile time
// (unrolled; R = 0: `rows`, at run time). For R > 0 and at most
// kTransposedJoints joints, A's rows are first copied to a local array,
// contiguous over the joints, so that the loop over the entries i of column j
// of M runs in SIMD lanes; each entry's sum is formed in the same order
// either way (r = 0, 1, ...), so both give the same bits.
constexpr Eigen::Index kTransposedJoints = 64;

template <int R>
void NormalEquations(const MatrixX& A, int rows, const VectorX& b, MatrixX& M, VectorX& h) {
  const int count = R > 0 ? R : rows;
  const Eigen::Index n = M.cols();
  if constexpr (R > 0) {
    if (n <= kTransposedJoints) {
      alignas(64) double at[R][kTransposedJoints];
      for (Eigen::Index c = 0; c < n; ++c) {
        for (int r = 0; r < R; ++r) at[r][c] = A(r, c);
      }
      for (Eigen::Index j = 0; j < n; ++j) {
        double aj[R];
        double hj = 0.0;
        for (int r = 0; r < R; ++r) {
          aj[r] = at[r][j];
          hj += aj[r] * b[r];
        }
        h[j] -= hj;
        double* mj = &M(0, j);
        for (Eigen::Index i = j; i < n; ++i) {
          double sum = 0.0;
          for (int r = 0; r < R; ++r) sum += at[r][i] * aj[r];
          mj[i] += sum;
        }
      }
      return;
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* aj = &A(0, j);
    double hj = 0.0;
    for (int r = 0; r < count; ++r) hj += aj[r] * b[r];
    h[j] -= hj;
    double* mj = &M(0, j);
    for (Eigen::Index i = j; i < n; ++i) {
      const double* ai = &A(0, i);
      double sum = 0.0;
      for (int r = 0; r < count; ++r) sum += ai[r] * aj[r];
      mj[i] += sum;
    }
  }
}

}  // namespace

HierarchicalQpSolver::HierarchicalQpSolver(std::string_view name, Priorities priorities,
                                           StackLayout layout)
    : name_(name), priorities_(priorities), layout_(layout) {}

std::unique_ptr<IkSolver> HierarchicalQpSolver::TwoLevel() {
  return std::make_unique<HierarchicalQpSolver>("hqp", Priorities::kStrict, StackLayout::kTwoLevel);
}

std::unique_ptr<IkSolver> HierarchicalQpSolver::ThreeLevel() {
  return std::make_unique<HierarchicalQpSolver>("hqp3", Priorities::kStrict,
                                                StackLayout::kThreeLevel);
}

std::unique_ptr<IkSolver> HierarchicalQpSolver::Weighted() {
  return std::make_unique<HierarchicalQpSolver>("wqp", Priorities::kWeighted,
                                                StackLayout::kWeighted);
}

Stack HierarchicalQpSolver::Arrange(Stack stack) const {
  if (priorities_ == Priorities::kStrict || stack.levels.size() <= 1) return stack;
  std::vector<StackTask> merged;
  for (auto& level : stack.levels) {
    for (StackTask& t : level) merged.push_back(std::move(t));
  }
  stack.levels.assign(1, std::move(merged));
  return stack;
}

void HierarchicalQpSolver::DoSetup() {
  const IkProblem& p = problem();
  const Stack& stack = p.stack();
  const int n = p.num_joints();
  const int levels = stack.num_levels();
  qp_.assign(levels, GoldfarbIdnaniSolver());
  problem_.assign(levels, QpProblem());
  solution_.assign(levels, QpSolution());
  reduced_qp_.assign(levels, GoldfarbIdnaniSolver());
  shortcut_.assign(levels, EqualityQpShortcut());
  reduced_problem_.assign(levels, QpProblem());
  reduced_solution_.assign(levels, QpSolution());
  level_qdot_.assign(levels, VectorX::Zero(n));
  slack_.assign(levels, VectorX::Zero(n));
  eliminated_problem_.assign(levels, QpProblem());
  reduced_rows_.assign(levels, 0);
  eliminated_solution_.assign(levels, QpSolution());
  piece_.assign(levels, Eigen::VectorXi::Zero(n));
  held_.assign(levels, Eigen::VectorXi::Zero(n));
  num_held_.assign(levels, 0);
  piece_H_diagonal_.setZero(n);
  piece_g_.setZero(n);
  skip_eliminated_.assign(levels, 0);
  skip_backoff_.assign(levels, 0);
  slack_level_one_last_ = false;
  level_counts_ = LevelCounts();
  level_damping_.assign(levels, p.pose_damping());
  int equality_rows = 0;    // least-squares rows of the levels above
  int inequality_rows = 0;  // constraints and inequality tasks down to this level
  for (const StackTask& t : stack.constraints) inequality_rows += t.task->rows();
  int max_rows = 1;
  curvature_level_ = -1;
  int objective_levels = 0;
  for (int k = 0; k < levels; ++k) {
    bool objectives = false, others = false;
    for (const StackTask& t : stack.levels[k]) {
      (t.task->kind() == TaskKind::kObjective ? objectives : others) = true;
    }
    objective_levels += objectives ? 1 : 0;
    if (objectives && !others) curvature_level_ = k;
  }
  if (objective_levels != 1) curvature_level_ = -1;
  for (int k = 0; k < levels; ++k) {
    bool rcm_only = true;
    for (const StackTask& t : stack.levels[k]) {
      if (!LeastSquares(t)) inequality_rows += t.task->rows();
      rcm_only &= t.task->type() == "rcm";
      max_rows = std::max(max_rows, t.task->rows() + t.task->max_extra_rows());
    }
    // Damping follows the task, not the level index: a level of RCM tasks
    // takes K_d1; any other the damping of the pose's level in the paper's
    // layout (K_d2 below the RCM, K_d1 without one). The manipulability
    // row's null-space step scales with K_t3 / K_d, so hqp, hqp3 and wqp
    // then take the same step.
    if (rcm_only) level_damping_[k] = settings().gains.K_d1;
    const int rows = equality_rows + inequality_rows;
    problem_[k].Resize(2 * n, rows);
    solution_[k].Resize(2 * n, rows);
    qp_[k].Setup(2 * n, rows);
    reduced_problem_[k].Resize(n, rows);
    reduced_solution_[k].Resize(n, rows);
    reduced_qp_[k].Setup(n, rows);
    eliminated_problem_[k].Resize(n, rows);
    eliminated_solution_[k].Resize(n, rows);
    shortcut_[k].Setup(n, rows);
    for (const StackTask& t : stack.levels[k]) {
      if (LeastSquares(t)) equality_rows += t.task->rows() + t.task->max_extra_rows();
    }
  }
  task_A_.setZero(max_rows, n);
  task_b_.setZero(max_rows);
  // SolveEliminated in the row space: at most every least-squares row.
  const int row_space_rows = std::max(equality_rows, 1);
  row_W_.setZero(row_space_rows, n);
  row_WT_.setZero(n, row_space_rows);
  row_scaled_.setZero(n);
  row_G_.setZero(row_space_rows, row_space_rows);
  row_rhs_.setZero(row_space_rows);
  row_v_.setZero(row_space_rows);
  row_G_diagonal_.setZero(row_space_rows);
  row_dinv_.setZero(n);
  row_x_.setZero(n);
  row_hold_.setZero(n);
  M_.setZero(n, n);
  h_.setZero(n);
}

// Loops over the lower triangle, mirrored: at n ~ 10 and at most 6 rows,
// Eigen's dynamic product packs its operands for its blocked kernel
// (callgrind, KC-2 + RCM with hqp: 2.7k instructions per task and step with
// it and a second pass for h, 2.5k with plain loops, which also build h;
// over kc2_helix_rcm's 100 points, 2.70M in all -> 1.71M with the SIMD
// columns of NormalEquations, at 204d2e7).
void HierarchicalQpSolver::AddNormalEquations(const MatrixX& A, int rows, const VectorX& b,
                                              MatrixX& M, VectorX& h) {
  switch (rows) {  // the row counts of the paper's tasks, unrolled
    case 1:
      NormalEquations<1>(A, rows, b, M, h);
      break;
    case 3:
      NormalEquations<3>(A, rows, b, M, h);
      break;
    case 6:
      NormalEquations<6>(A, rows, b, M, h);
      break;
    default:
      NormalEquations<0>(A, rows, b, M, h);
  }
  const Eigen::Index n = M.cols();
  for (Eigen::Index j = 1; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i) M(i, j) = M(j, i);
  }
}

int HierarchicalQpSolver::LoadLeastSquares(int level, int index, MatrixX& A, VectorX* b, int row,
                                           double sign) const {
  const StackTask& t = problem().stack().levels[level][index];
  const IkEvaluation::TaskRows& rows = evaluation().level_rows(level, index);
  const double w = std::sqrt(t.weight);
  const int own = t.task->rows();  // then rows.extra_rows (Task::EvaluateExtra)
  const int extra = rows.extra_rows;
  const bool objective = t.task->kind() == TaskKind::kObjective;
  // eq. 13 for an objective: the row dt grad(log m)^T qdot = K_r3.
  const double scale = sign * (objective ? w * settings().dt : w);
  // Column by column with plain loops: Eigen's assignment of a block of
  // middle rows costs about three times the copy at these sizes (callgrind).
  const Eigen::Index n = A.cols();
  const Eigen::Index A_stride = A.outerStride(), J_stride = rows.jacobian.outerStride();
  const Eigen::Index E_stride = rows.extra_jacobian.outerStride();
  double* a = A.data() + row;
  const double* jacobian = rows.jacobian.data();
  const double* extra_jacobian = rows.extra_jacobian.data();
  for (Eigen::Index c = 0; c < n; ++c, a += A_stride, jacobian += J_stride) {
    for (int r = 0; r < own; ++r) a[r] = scale * jacobian[r];
  }
  a = A.data() + row + own;
  for (Eigen::Index c = 0; extra > 0 && c < n; ++c, a += A_stride, extra_jacobian += E_stride) {
    for (int r = 0; r < extra; ++r) a[r] = scale * extra_jacobian[r];
  }
  if (b != nullptr) {
    double* out = b->data() + row;
    const double target = w * t.gain * objective_scale();
    const double gain = -w * t.gain;
    for (int r = 0; r < own; ++r) out[r] = objective ? target : gain * rows.value[r];
    for (int r = 0; r < extra; ++r) out[own + r] = gain * rows.extra_value[r];
  }
  return own + extra;
}

void HierarchicalQpSolver::OnSolveStart() {
  // Each Solve starts cold: its result does not depend on the solves before
  // (slack_ needs no reset: a step writes each level's before reading it).
  for (std::size_t k = 0; k < piece_.size(); ++k) {
    piece_[k].setZero();
    held_[k].setZero();
    num_held_[k] = 0;
    qp_[k].ResetWarmStart();
    reduced_qp_[k].ResetWarmStart();
    skip_eliminated_[k] = 0;
    skip_backoff_[k] = 0;
  }
  slack_level_one_last_ = false;
}

bool HierarchicalQpSolver::LoadRowSpace(int k) {
  const IkEvaluation& p = evaluation();
  const Stack& stack = p.stack();
  const int n = p.num_joints();
  if (!row_space_enabled_ || !stack.constraints.empty() || skip_eliminated_[k] > 0 ||
      (k == curvature_level_ && objective_curvature() != nullptr)) {
    return false;
  }
  int rows = 0;  // the level's active rows and every least-squares row above
  for (int j = 0; j <= k; ++j) {
    for (int i = 0; i < static_cast<int>(stack.levels[j].size()); ++i) {
      const StackTask& t = stack.levels[j][i];
      if (!LeastSquares(t)) return false;  // an inequality row applies
      if (j < k || Active(t)) rows += t.task->rows() + p.level_rows(j, i).extra_rows;
    }
  }
  // Fewer rows than joints: then G is smaller than the n x n normal
  // matrix, and measured (callgrind) no dearer to build and factor.
  if (rows >= n) return false;
  // Level k's rows with their targets, then (negated: W = [A; -C]) the
  // equality rows of the levels above, at the values the last level reached.
  int r = 0;
  for (int i = 0; i < static_cast<int>(stack.levels[k].size()); ++i) {
    if (Active(stack.levels[k][i])) r += LoadLeastSquares(k, i, row_W_, &row_rhs_, r);
  }
  row_tasks_ = r;
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < static_cast<int>(stack.levels[j].size()); ++i) {
      r += LoadLeastSquares(j, i, row_W_, nullptr, r, /*sign=*/-1.0);
    }
  }
  row_count_ = r;
  for (int i = 0; i < r; ++i) {
    for (int c = 0; c < n; ++c) row_WT_(c, i) = row_W_(i, c);
  }
  // rhs of the equality rows: -d = -C qdot_{k-1} = W_C qdot_{k-1}.
  if (k > 0) {
    const VectorX& qdot_prev = level_qdot_[k - 1];
    for (int q = row_tasks_; q < r; ++q) row_rhs_[q] = 0.0;
    for (int c = 0; c < n; ++c) {
      const double* w = &row_W_(0, c);
      for (int q = row_tasks_; q < r; ++q) row_rhs_[q] += w[q] * qdot_prev[c];
    }
  }
  return true;
}

bool HierarchicalQpSolver::SolvePieceInRowSpace(int k, double K_w, const Eigen::VectorXi& piece,
                                                const Eigen::VectorXi& held,
                                                const VectorX& hold_value) {
  const IkEvaluation& p = evaluation();
  const int n = p.num_joints();
  const int m = row_count_;
  const double K_d = level_damping_[k];
  const double free_inverse = 1.0 / K_d, piece_inverse = 1.0 / (K_d + K_w);
  // x = z + Dinv W^T v, z_j the part fixed by the piece (Dinv r) or a hold.
  for (int j = 0; j < n; ++j) {
    if (held[j] != 0) {
      row_dinv_[j] = 0.0;
      row_x_[j] = hold_value[j];
    } else if (piece[j] != 0) {
      row_dinv_[j] = piece_inverse;
      row_x_[j] =
          piece_inverse * (K_w * (piece[j] > 0 ? p.velocity_upper()[j] : p.velocity_lower()[j]));
    } else {
      row_dinv_[j] = free_inverse;
      row_x_[j] = 0.0;
    }
  }
  // rhs = [b; -d] - W z, then G = diag(I, 0) + W Dinv W^T (lower
  // triangle), entry by entry as dot products over the joints of the rows'
  // copy row_WT_ (n x m, each row of W contiguous): at a few rows, loops
  // over the rows are too short for SIMD lanes to pay.
  for (int j = 0; j < m; ++j) row_v_[j] = row_rhs_[j];
  for (int c = 0; c < n; ++c) {
    const double z = row_x_[c];
    if (z == 0.0) continue;
    const double* w = &row_W_(0, c);
    for (int j = 0; j < m; ++j) row_v_[j] -= w[j] * z;
  }
  for (int j = 0; j < m; ++j) {
    const double* wj = &row_WT_(0, j);
    for (int c = 0; c < n; ++c) row_scaled_[c] = row_dinv_[c] * wj[c];
    for (int i = j; i < m; ++i) {
      const double* wi = &row_WT_(0, i);
      double sum = i == j && i < row_tasks_ ? 1.0 : 0.0;
      for (int c = 0; c < n; ++c) sum += wi[c] * row_scaled_[c];
      row_G_(i, j) = sum;
    }
  }
  for (int i = 0; i < m; ++i) row_G_diagonal_[i] = row_G_(i, i);
  if (!CholeskyInPlace(row_G_, m, 0.0)) return false;
  // The equality rows must stay independent (in the metric Dinv), as in
  // the shortcut; nearer dependence goes to the solvers that detect it.
  for (int i = row_tasks_; i < m; ++i) {
    if (!(row_G_(i, i) >=
          EqualityQpShortcut::kIndependenceTolerance * std::sqrt(row_G_diagonal_[i]))) {
      return false;
    }
  }
  ForwardSubstitute(row_G_, m, row_v_.data());
  BackSubstitute(row_G_, m, row_v_.data());
  for (int c = 0; c < n; ++c) {
    if (held[c] != 0) continue;
    const double* w = &row_W_(0, c);
    double sum = 0.0;
    for (int i = 0; i < m; ++i) sum += w[i] * row_v_[i];
    row_x_[c] += row_dinv_[c] * sum;
  }
  return row_x_.allFinite();
}

bool HierarchicalQpSolver::SolveEliminated(int k, double K_w, bool row_space) {
  const IkEvaluation& p = evaluation();
  const QpProblem& reduced = reduced_problem_[k];
  QpProblem& qp = eliminated_problem_[k];
  const QpSolution& solution = eliminated_solution_[k];
  const VectorX& x = row_space ? row_x_ : solution.x;
  const VectorX& lb = p.velocity_lower();
  const VectorX& ub = p.velocity_upper();
  Eigen::VectorXi& piece = piece_[k];
  Eigen::VectorXi& held = held_[k];
  const int n = p.num_joints();
  // Below level 1, qdot = u + s lies within the joint bounds widened by the
  // slack range of the level above (s is free at level 1). These bounds are
  // hard: a joint that would cross one is held on it (its row and column of
  // the piece's QP replaced by x_j = bound, so that it holds exactly) while
  // its multiplier says the bound is active. A level starts from the joints
  // it held in the last step. So qp has no bounds of its own (those of
  // QpProblem::Resize, infinite).
  const bool hard = k > 0;
  auto hard_upper = [&](int j) { return ub[j] + std::max(slack_[k - 1][j], 0.0); };
  auto hard_lower = [&](int j) { return lb[j] + std::min(slack_[k - 1][j], 0.0); };
  int& num_held = num_held_[k];
  // Level 1 starts from its last piece (OnSolveStart clears it), a level
  // below from the piece of the level above in this step.
  if (hard) PieceOf(slack_[k - 1], piece);
  bool rows_changed = true;  // qp's rows differ from reduced's
  for (int pass = 0; pass < kMaxPieces; ++pass) {
    if (row_space) {
      for (int j = 0; num_held > 0 && j < n; ++j) {
        if (held[j] != 0) row_hold_[j] = held[j] > 0 ? hard_upper(j) : hard_lower(j);
      }
      if (!SolvePieceInRowSpace(k, K_w, piece, held, row_hold_)) break;
    } else {
      // The piece's quadratic: K_w/2 (qdot_j - bound_j)^2 for each joint beyond a bound.
      qp.H = M_;
      qp.g = h_;
      for (int j = 0; j < n; ++j) {
        if (piece[j] == 0) continue;
        qp.H(j, j) += K_w;
        qp.g[j] -= K_w * (piece[j] > 0 ? ub[j] : lb[j]);
      }
      if (rows_changed) {
        qp.A = reduced.A;
        qp.lbA = reduced.lbA;
        qp.ubA = reduced.ubA;
      }
      rows_changed = num_held > 0;
      if (num_held > 0) {
        // The held joints' multipliers are read off the piece's H and g.
        piece_H_diagonal_ = qp.H.diagonal();
        piece_g_ = qp.g;
        for (int j = 0; j < n; ++j) {
          if (held[j] == 0) continue;
          const double bound = held[j] > 0 ? hard_upper(j) : hard_lower(j);
          qp.g.noalias() += bound * qp.H.col(j);
          qp.lbA.noalias() -= bound * qp.A.col(j);
          qp.ubA.noalias() -= bound * qp.A.col(j);
          qp.H.col(j).setZero();
          qp.H.row(j).setZero();
          qp.H(j, j) = 1.0;
          qp.g[j] = -bound;
          qp.A.col(j).setZero();
        }
      }
      if (!shortcut_[k].Solve(qp, eliminated_solution_[k])) break;
    }
    // The piece is decided without a tolerance: a joint a distance e on the
    // wrong side of its bound would change the gradient by K_w e, and K_w
    // (1e4) is many orders above the damping that fixes the null-space step;
    // so is a joint's crossing of its hard bound.
    bool settled = true;
    int release = -1;  // the held joint whose multiplier is most wrong-signed
    double worst = 0.0;
    for (int j = 0; j < n; ++j) {
      int side = x[j] > ub[j] ? 1 : (x[j] < lb[j] ? -1 : 0);
      if (hard && held[j] != 0) {
        // The bound's multiplier is -r_j, r the gradient of the piece's
        // Lagrangian in x_j (qp_problem.h's convention, r = H x + g + A^T y
        // of the piece): >= 0 at an upper bound, <= 0 at a lower one for the
        // bound to be active.
        const double r = row_space ? HeldGradientInRowSpace(k, K_w, piece, j)
                                   : M_.row(j).dot(x) + (piece_H_diagonal_[j] - M_(j, j)) * x[j] +
                                         piece_g_[j] +
                                         reduced.A.col(j).dot(solution.constraint_multipliers);
        if (held[j] * r > worst) {
          worst = held[j] * r;
          release = j;
        }
      } else if (hard && side != 0 && (side > 0 ? x[j] > hard_upper(j) : x[j] < hard_lower(j))) {
        held[j] = side;
        ++num_held;
        settled = false;
      }
      // A held joint lies beyond its joint bound exactly when its hard bound does.
      if (hard && held[j] != 0) {
        side = held[j] > 0 ? (hard_upper(j) > ub[j] ? 1 : 0) : (hard_lower(j) < lb[j] ? -1 : 0);
      }
      settled &= side == piece[j];
      piece[j] = side;
    }
    if (release >= 0) {
      held[release] = 0;
      --num_held;
      settled = false;
    }
    if (!settled) continue;
    level_qdot_[k] = x;
    for (int j = 0; j < n; ++j) {
      slack_[k][j] = piece[j] > 0 ? x[j] - ub[j] : (piece[j] < 0 ? x[j] - lb[j] : 0.0);
    }
    return true;
  }
  held.setZero();
  num_held = 0;
  return false;
}

double HierarchicalQpSolver::HeldGradientInRowSpace(int k, double K_w, const Eigen::VectorXi& piece,
                                                    int j) const {
  // D x - r - W^T v at x_j (zero for a joint that is not held).
  const IkEvaluation& p = evaluation();
  const double bound = piece[j] > 0 ? p.velocity_upper()[j] : p.velocity_lower()[j];
  const double D = level_damping_[k] + (piece[j] != 0 ? K_w : 0.0);
  const double r = piece[j] != 0 ? K_w * bound : 0.0;
  const double* w = &row_W_(0, j);
  double sum = 0.0;
  for (int i = 0; i < row_count_; ++i) sum += w[i] * row_v_[i];
  return D * row_x_[j] - r - sum;
}

StepStatus HierarchicalQpSolver::DoStep(Eigen::Ref<VectorX> qdot) {
  const IkEvaluation& p = evaluation();
  const Stack& stack = p.stack();
  const TaskGains& gains = settings().gains;
  const int n = p.num_joints();
  solved_levels_ = 0;
  for (int k = 0; k < stack.num_levels(); ++k) {
    bool any_task = false;
    for (const StackTask& t : stack.levels[k]) any_task |= Active(t);
    if (!any_task) break;  // objectives only, and not optimising: so are the levels below
    for (int i = 0; i < static_cast<int>(stack.levels[k].size()); ++i) {
      if (!p.level_rows(k, i).valid) return StepStatus::kNumericalError;
    }
    solved_levels_ = k + 1;
    const double K_d = level_damping_[k];
    const double K_w = k == 0 ? gains.K_w1 : gains.K_w2;
    if (LoadRowSpace(k) && SolveEliminated(k, K_w, /*row_space=*/true)) {
      ++level_counts_.row_space;
      level_counts_.row_space_with_slack += slack_[k].isZero(0.0) ? 0 : 1;
      level_counts_.row_space_with_hold += num_held_[k] > 0 ? 1 : 0;
      continue;
    }

    // Objective of eq. 1 in qdot: 1/2 qdot^T M qdot + h^T qdot.
    M_.setZero();
    M_.diagonal().setConstant(K_d);
    h_.setZero();
    for (int i = 0; i < static_cast<int>(stack.levels[k].size()); ++i) {
      const StackTask& t = stack.levels[k][i];
      if (!Active(t) || !LeastSquares(t)) continue;
      const int rows = LoadLeastSquares(k, i, task_A_, &task_b_, 0);
      AddNormalEquations(task_A_, rows, task_b_, M_, h_);
    }
    // The objectives' level: + dt^2 B, B the secant model of -Hess of their
    // weighted sum (eq. 13's row then asks for its gain along a
    // quasi-Newton direction; docs/manipulability.md).
    if (k == curvature_level_) {
      if (const SecantModel* curvature = objective_curvature()) {
        const double dt = settings().dt;
        M_ += (dt * dt) * curvature->matrix();
      }
    }
    // The level in qdot alone, qdot within the joint bounds (the slack-free
    // problem: see the header for when it is the level's exact solution);
    // its H and g, M_ and h_, are copied in only for the dual method below.
    QpProblem& reduced = reduced_problem_[k];
    reduced.lb = p.velocity_lower();
    reduced.ub = p.velocity_upper();
    int r = 0;
    // Equality rows of every higher task, at the values the last level reached.
    if (k > 0) {
      const VectorX& qdot_prev = level_qdot_[k - 1];
      for (int j = 0; j < k; ++j) {
        for (int i = 0; i < static_cast<int>(stack.levels[j].size()); ++i) {
          if (!LeastSquares(stack.levels[j][i])) continue;
          const int rows = LoadLeastSquares(j, i, reduced.A, nullptr, r);
          reduced.lbA.segment(r, rows).noalias() = reduced.A.middleRows(r, rows) * qdot_prev;
          reduced.ubA.segment(r, rows) = reduced.lbA.segment(r, rows);
          r += rows;
        }
      }
    }
    // Inequality rows (velocity dampers): constraints, then the inequality
    // tasks of this level and the levels above.
    auto inequality = [&](const StackTask& t, const IkEvaluation::TaskRows& rows) {
      const int m = t.task->rows();
      reduced.A.middleRows(r, m) = rows.jacobian;
      reduced.lbA.segment(r, m) = -t.gain * rows.value;
      reduced.ubA.segment(r, m).setConstant(kQpInfinity);
      r += m;
    };
    for (int j = 0; j < static_cast<int>(stack.constraints.size()); ++j) {
      if (!p.constraint_rows(j).valid) return StepStatus::kNumericalError;
      inequality(stack.constraints[j], p.constraint_rows(j));
    }
    for (int j = 0; j <= k; ++j) {
      for (int i = 0; i < static_cast<int>(stack.levels[j].size()); ++i) {
        if (!LeastSquares(stack.levels[j][i])) inequality(stack.levels[j][i], p.level_rows(j, i));
      }
    }
    // The rows of Task::EvaluateExtra that the tasks did not add here stay
    // free (as QpProblem::Resize left them until a step wrote them).
    if (const int free_rows = reduced_rows_[k] - r; free_rows > 0) {
      reduced.A.middleRows(r, free_rows).setZero();
      reduced.lbA.segment(r, free_rows).setConstant(-kQpInfinity);
      reduced.ubA.segment(r, free_rows).setConstant(kQpInfinity);
    }
    reduced_rows_[k] = r;

    // First with the slack eliminated (the header), unless that failed at
    // this level in the steps just before.
    if (skip_eliminated_[k] > 0) {
      --skip_eliminated_[k];
    } else if (SolveEliminated(k, K_w, /*row_space=*/false)) {
      skip_backoff_[k] = 0;
      ++level_counts_.eliminated;
      level_counts_.eliminated_with_slack += slack_[k].isZero(0.0) ? 0 : 1;
      level_counts_.eliminated_with_hold += num_held_[k] > 0 ? 1 : 0;
      continue;
    } else {
      skip_backoff_[k] = std::min(std::max(1, 2 * skip_backoff_[k]), kMaxSkippedSteps);
      skip_eliminated_[k] = skip_backoff_[k];
    }
    ++level_counts_.dual;
    // Below a slack-free level, s is bounded to 0 and the level is the
    // reduced problem exactly; at level 1 it is the level's solution when no
    // joint bound is active (then s = 0 is optimal: the slack's gradient is
    // the bounds' multipliers).
    // A level that needed the slack in the last step (a joint held at its
    // bound, e.g. a point that cannot converge) goes to [u; s] directly.
    const bool slack_free_above = k == 0 || slack_[k - 1].isZero(0.0);
    if (slack_free_above && !(k == 0 && slack_level_one_last_)) {
      reduced.H = M_;
      reduced.g = h_;
      const QpStatus status = reduced_qp_[k].Solve(reduced, reduced_solution_[k]);
      const bool exact = k > 0 || (status == QpStatus::kOptimal &&
                                   reduced_solution_[k].bound_multipliers.isZero(0.0));
      if (exact) {
        if (status != QpStatus::kOptimal) {
          // The higher level's optimum satisfies this level's equality rows by
          // construction; a failure here is numerical (near-dependent rows of an
          // almost rank-deficient J_rcm) or this level's own inequalities cannot
          // be met with the levels above: keep the higher level's solution.
          level_qdot_[k] = level_qdot_[k - 1];
          slack_[k] = slack_[k - 1];
          continue;
        }
        level_qdot_[k] = reduced_solution_[k].x;
        slack_[k].setZero();
        continue;
      }
    }

    // The level in x = [u; s], qdot = u + s: u within the joint bounds; s
    // free at level 1, then kept.
    QpProblem& qp = problem_[k];
    qp.H.topLeftCorner(n, n) = M_;
    qp.H.topRightCorner(n, n) = M_;
    qp.H.bottomLeftCorner(n, n) = M_;
    qp.H.bottomRightCorner(n, n) = M_;
    qp.H.bottomRightCorner(n, n).diagonal().array() += K_w;
    qp.g.head(n) = h_;
    qp.g.tail(n) = h_;
    qp.lb.head(n) = reduced.lb;
    qp.ub.head(n) = reduced.ub;
    if (k == 0) {
      qp.lb.tail(n).setConstant(-kQpInfinity);
      qp.ub.tail(n).setConstant(kQpInfinity);
    } else {
      qp.lb.tail(n) = slack_[k - 1].cwiseMin(0.0);
      qp.ub.tail(n) = slack_[k - 1].cwiseMax(0.0);
    }
    qp.A.leftCols(n) = reduced.A;
    qp.A.rightCols(n) = reduced.A;
    qp.lbA = reduced.lbA;
    qp.ubA = reduced.ubA;

    const QpStatus status = qp_[k].Solve(qp, solution_[k]);
    if (status != QpStatus::kOptimal && k > 0) {
      // As above: keep the higher level's solution.
      level_qdot_[k] = level_qdot_[k - 1];
      slack_[k] = slack_[k - 1];
      continue;
    }
    if (status == QpStatus::kInfeasible) return StepStatus::kInfeasible;
    if (status != QpStatus::kOptimal) return StepStatus::kNumericalError;
    level_qdot_[k] = solution_[k].x.head(n) + solution_[k].x.tail(n);
    slack_[k] = solution_[k].x.tail(n);
  }
  slack_level_one_last_ = solved_levels_ > 0 && !slack_[0].isZero(0.0);
  // The next step's level 1 starts from this one's piece, however solved.
  if (solved_levels_ > 0) PieceOf(slack_[0], piece_[0]);
  if (solved_levels_ == 0) {
    qdot.setZero();
    return StepStatus::kOk;
  }
  qdot = level_qdot_[solved_levels_ - 1];
  return StepStatus::kOk;
}

bool HierarchicalQpSolver::LevelStep(int k, Eigen::Ref<VectorX> qdot_levels) const {
  if (!strict_priorities() || k < 0 || k >= solved_levels_ - 1) return false;
  qdot_levels = level_qdot_[k];
  return true;
}

}  // namespace rcmik
