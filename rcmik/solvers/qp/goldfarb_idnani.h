// rcmik's real-time dense QP backend: the dual active-set method of Goldfarb
// and Idnani ("A numerically stable dual method for solving strictly convex
// quadratic programs", Math. Programming 27, 1983).
//
// Per Solve: one Cholesky H = L L^T, J = L^-T, x = -H^-1 g (the unconstrained
// minimiser). Each constraint side is a normal n and bound b with n^T x >= b
// (a lower side: n = a, b = lo; an upper side: n = -a, b = -up), so bounds and
// two-sided rows are native and a row is active at one side at a time.
// J and the upper triangular R (J^T N = [R; 0] for the active normals N) are
// updated with Givens rotations on every add and drop; nothing is
// refactorised.
//
//  1. Equalities (lb == ub, lbA == ubA) are added first, as one batch: the
//     independent ones are appended to the factorisation, then x jumps to the
//     minimiser on their manifold. A dependent equality (the part of J^T n
//     outside the active span <= linear_dependence_tolerance * ||J^T n||) is
//     redundant if satisfied there, else it proves infeasibility.
//  2. Dual iteration: pick the most violated side (violation / ||a||); take
//     the dual step that keeps active inequality multipliers >= 0, dropping
//     the side whose multiplier reaches 0 first (partial step) until the new
//     side becomes active (full step). Equalities are never dropped.
//  3. A violated side whose normal depends on active sides that cannot be
//     dropped proves infeasibility: kInfeasible with a Farkas certificate in
//     the multipliers (QpSolution::has_certificate).
//
// iterations counts dual steps: added equalities, constraint additions and
// drops (plus the drops of a warm start). max_iterations caps them per
// attempt: a warm start that fails (kMaxIterations, kNumericalError, or a
// non-finite value while building it) is retried once from cold.
//
// Warm start (Options::warm_start, same n and m as the previous successful
// Solve): after the equality phase, the previous solve's active inequality
// sides (still finite and linearly independent) are appended to the
// factorisation, x moves to the minimiser on that active manifold, and sides
// with negative multipliers are dropped, most negative first, re-solving after
// each drop, until all are >= 0. That is a primal-dual consistent start (x
// minimises the QP subject to the active sides, with admissible multipliers),
// from which step 2 continues.
//
// Factorisation reuse (Options::reuse_factorization): when the lower triangle
// of H is bitwise equal to the previous Solve's, its Cholesky factor and
// L^-T are reused. When A is equal too, the previous solve ended optimal,
// the equality pattern (which sides have lb == ub) is the same and it had no
// redundant equality, the warm start keeps the previous final factorisation
// (J, R of the active set) instead of rebuilding it: sides whose bound became
// infinite are dropped, then x, u are recomputed for the new g and bounds on
// that active set (x = x0 + J1 R^-T (b - N^T x0), x0 = -J J^T g) and
// negative multipliers dropped as above. After kMaxFactorizationReuses such
// solves in a row the factorisation is rebuilt (this bounds the drift of rounding).
//
// Memory: after Setup(n, m), Solve() on a problem of the same sizes does no
// heap allocation (all workspaces are preallocated; a test counts
// allocations). A Solve with other sizes calls Setup() itself first.
//
// Only the lower triangle of H is read. H must be positive definite: a
// Cholesky pivot L_jj^2 <= positive_definite_tolerance * max_j H_jj gives
// kNumericalError, with the reason in last_message().
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "rcmik/solvers/qp/qp_problem.h"

namespace rcmik {

class GoldfarbIdnaniSolver final : public QpSolver {
 public:
  struct Options {
    // Cap on dual steps (equalities, additions, drops) per attempt.
    int max_iterations = 1000;
    // A side counts as satisfied when violated by at most this distance
    // (violation / ||row||, so in units of x).
    double feasibility_tolerance = 1e-9;
    // A new normal is linearly dependent on the active ones when the part of
    // J^T n outside the active span has norm <= this times ||J^T n||.
    double linear_dependence_tolerance = 1e-10;
    // H is rejected as not positive definite when a Cholesky pivot L_jj^2 is
    // <= this times the largest diagonal entry of H.
    double positive_definite_tolerance = 1e-14;
    // Start from the previous optimal solve's active set when sizes match.
    bool warm_start = true;
    // Reuse the factorisation of H (and, with warm_start and an unchanged A,
    // of the previous active set) when the data are bitwise unchanged.
    bool reuse_factorization = true;
  };

  // What the last Solve did (for benchmarks and tests).
  struct Statistics {
    int equality_steps = 0;          // dual steps spent adding equalities
    int warm_start_sides = 0;        // previous sides appended by the warm start
    int additions = 0;               // inequality sides added by the dual iteration
    int drops = 0;                   // sides dropped (warm start and dual iteration)
    bool reused_hessian = false;     // Cholesky of H and L^-T reused
    bool reused_active_set = false;  // the previous active set's J, R reused
    bool retried_cold = false;       // the warm attempt failed and was redone cold
    // Inequality active-set changes: what a warm start should keep small.
    int active_set_changes() const { return additions + drops; }
  };

  // Consecutive solves that reuse the previous active set's factorisation
  // before it is rebuilt from H.
  static constexpr int kMaxFactorizationReuses = 64;

  GoldfarbIdnaniSolver() : GoldfarbIdnaniSolver(Options{}) {}
  explicit GoldfarbIdnaniSolver(const Options& options);

  std::string_view name() const override { return "goldfarb_idnani"; }
  void Setup(int num_variables, int num_constraints) override;
  QpStatus Solve(const QpProblem& problem, QpSolution& solution) override;
  std::string_view last_message() const override { return message_; }

  // Forgets the previous active set and factorisations: the next Solve starts cold.
  void ResetWarmStart() {
    previous_count_ = -1;
    active_set_reusable_ = false;
    hessian_valid_ = false;
  }
  // Number of active sides in the last solution (bounds and rows).
  int num_active() const { return num_active_; }
  const Statistics& statistics() const { return statistics_; }

  const Options& options() const { return options_; }
  void set_options(const Options& options) { options_ = options; }

 private:
  // Outcome of one attempt to add a constraint side.
  enum class AddResult { kAdded, kRedundant, kInfeasible, kMaxIterations, kNumericalError };

  // Constraint ids: 0..n-1 are bounds, n..n+m-1 rows. side: +1 lower
  // (normal +a, a^T x >= lo), -1 upper (normal -a, -a^T x >= -up).
  bool CheckInputs(const QpProblem& problem);       // sets message_, input_status_
  bool FactorizeHessian(const QpProblem& problem);  // L, or message_ on failure
  void InvertFactor();                              // J_start_ = L^-T
  void StartUnconstrained();                        // J = L^-T, x = -H^-1 g, q = 0
  enum class Start { kCold, kWarm, kReuse };
  bool ReuseActiveSet();  // Start::kReuse: previous J, R; x0 = -J J^T g
  QpStatus SolveOnce(QpSolution& solution, Start start, bool& warm_failed, int& iterations);
  // Start::kCold / kWarm: StartUnconstrained, then the equality batch and the
  // deferred equalities. kAdded on success, else the failing side in
  // failed_id_ / failed_side_ (-1 / 0 when there is none).
  AddResult StartWithEqualities(bool warm, int& iterations);
  double Bound(int id, int side) const;      // b of the side
  double Slack(int id, int side) const;      // n^T x - b (< 0: violated)
  void SetState(int id, std::int8_t state);  // state_ and penalty_
  void ComputeJtn(int id, int side);         // d = J^T n
  bool IsDependent() const;                  // d has (almost) no part outside the active span
  // out = R^-1 rhs on entries first..q-1.
  void BackSolveR(const VectorX& rhs, VectorX& out, int first = 0) const;
  // u(0:count) from stationarity (R u = J1^T (H x + g)) given u(count:q).
  void RefreshLeadingMultipliers(int count);
  void UpdateAx();  // Ax = A x
  AddResult AddConstraint(int id, int side, bool is_equality, int& iterations);
  // Appends the side whose J^T n is in d: rotates J, writes R column q.
  void AppendToFactorization(int id, int side, bool is_equality, double multiplier);
  void DropActive(int k);  // removes active position k; rotates J, R and d
  // x, u minimising on the active set from the base x_equality_ / u_equality_.
  bool SolveOnActiveSet(int num_base);
  int SelectViolated(int& side) const;  // most violated free side or -1
  void FillCertificate(int id, int side, QpSolution& solution) const;
  void FillSolution(const QpProblem& problem, QpSolution& solution) const;

  Options options_;
  int n_ = -1;
  int m_ = -1;
  std::string_view message_ = "not solved";
  QpStatus input_status_ = QpStatus::kNumericalError;

  // Problem data copied or derived per Solve.
  MatrixX L_;                         // n x n lower Cholesky factor, H = L L^T
  VectorX inv_l_diagonal_;            // n, 1 / L_ii
  std::vector<int> l_end_;            // n, rows l_end_[j].. of column j of L are zero
  MatrixX J_start_;                   // n x n, L^-T (upper triangular)
  MatrixX H_previous_;                // n x n, lower triangle of the factorised H
  MatrixX A_previous_;                // m x n, A of the previous Solve
  bool hessian_valid_ = false;        // L_, J_start_ factorise H_previous_
  bool a_valid_ = false;              // A_previous_, inv_row_norm_, zero_row_ are current
  bool active_set_reusable_ = false;  // J_, R_ and the active set hold the last optimum
  int reuse_count_ = 0;               // consecutive Start::kReuse solves
  int num_redundant_ = 0;             // redundant equalities of the running solve
  bool equalities_solved_ = false;    // x_, u_ minimise on the equalities (StartWithEqualities)
  int failed_id_ = -1;                // side that ended StartWithEqualities early
  int failed_side_ = 0;
  int stale_leading_ = 0;              // leading multipliers not updated by the dual steps
  MatrixX J_;                          // n x n, J = L^-T Q
  MatrixX R_;                          // n x n, upper-left q x q block used
  VectorX inv_r_diagonal_;             // n, 1 / R_jj for the active block
  VectorX inv_row_norm_;               // m, 1 / ||A_i|| (1 for a zero row)
  std::vector<std::int8_t> zero_row_;  // m, A_i == 0
  const QpProblem* problem_ = nullptr;

  // Iterate.
  VectorX x_;                     // n
  VectorX Ax_;                    // m
  VectorX u_;                     // n, multipliers of the active sides (>= 0 for inequalities)
  int q_ = 0;                     // number of active sides
  std::vector<int> active_id_;    // n
  std::vector<int> active_side_;  // n
  std::vector<std::int8_t> is_equality_active_;  // n, per active position
  std::vector<std::int8_t> state_;        // n + m: 0 free, +-1 active side, 2 redundant, 3 deferred
  std::vector<std::int8_t> is_equality_;  // n + m
  VectorX penalty_;            // n + m: 0 for free sides, -inf otherwise (SelectViolated)
  mutable VectorX violation_;  // n + m, scratch of SelectViolated

  // Step workspaces.
  VectorX d_;           // n, J^T n_p
  VectorX z_;           // n, primal direction
  VectorX r_;           // n, dual direction
  VectorX Az_;          // m, scratch
  VectorX w_;           // n, scratch
  VectorX rotation_c_;  // n, Givens cosines of one update
  VectorX rotation_s_;  // n, Givens sines of one update
  VectorX x_equality_;  // n, base point of SolveOnActiveSet
  VectorX u_equality_;  // n, base multipliers of SolveOnActiveSet

  // Previous solution's active inequality sides (warm start).
  std::vector<int> previous_id_;
  std::vector<int> previous_side_;
  int previous_count_ = -1;        // -1: no previous solution to warm start from
  int previous_count_valid_ = -1;  // previous_count_ as seen by the running Solve
  int num_active_ = 0;
  Statistics statistics_;
};

}  // namespace rcmik
