// The dense strictly convex QP that every rcmik QP backend solves, its
// solution, and the abstract backend interface.
//
//   min  1/2 x^T H x + g^T x
//   s.t. lb  <= x   <= ub     (box bounds, n)
//        lbA <= A x <= ubA    (two-sided general rows, m)
//
// H is symmetric positive definite. A side set to +-infinity is disabled; a
// row (or bound) with equal lower and upper values is an equality.
//
// Multiplier convention (all backends):
//   H x + g + A^T y_A + y_b = 0,
//   y_i >= 0 when constraint i is active at its upper side,
//   y_i <= 0 when it is active at its lower side,
//   y_i == 0 when it is inactive; equalities may have either sign.
// For kInfeasible results the multipliers may instead hold a Farkas
// certificate in the same convention (see QpSolution).
#pragma once

#include <limits>
#include <string>
#include <string_view>

#include "rcmik/kinematics/types.h"

namespace rcmik {

inline constexpr double kQpInfinity = std::numeric_limits<double>::infinity();

struct QpProblem {
  QpProblem() = default;
  QpProblem(int num_variables, int num_constraints) { Resize(num_variables, num_constraints); }

  // Sizes every field; H = identity, g = 0, A = 0, all bounds open (+-inf).
  void Resize(int num_variables, int num_constraints);

  int num_variables() const { return static_cast<int>(g.size()); }
  int num_constraints() const { return static_cast<int>(A.rows()); }

  // Empty if the problem is well formed, else a message naming the first bad
  // field with its sizes or entry: size mismatches, non-finite H/g/A, NaN
  // bounds, lb > ub, lbA > ubA, a lower side at +inf or an upper side at -inf,
  // an asymmetric H. Positive definiteness is checked by the solvers.
  std::string Validate() const;

  MatrixX H;    // n x n, symmetric positive definite
  VectorX g;    // n, linear cost
  VectorX lb;   // n, lower bounds on x (-inf: none)
  VectorX ub;   // n, upper bounds on x (+inf: none)
  MatrixX A;    // m x n, general constraint rows
  VectorX lbA;  // m, lower bounds on A x (-inf: none)
  VectorX ubA;  // m, upper bounds on A x (+inf: none)
};

enum class QpStatus {
  kOptimal,         // KKT point found within the solver's tolerances
  kInfeasible,      // the constraints have no common point
  kMaxIterations,   // iteration cap reached; x is the last iterate
  kNumericalError,  // bad input (non-finite, H not positive definite) or breakdown
};

std::string_view ToString(QpStatus status);

struct QpSolution {
  // Sizes every field (no allocation when the sizes are unchanged).
  void Resize(int num_variables, int num_constraints);

  VectorX x;                       // n, primal solution
  VectorX bound_multipliers;       // n, y_b (sign convention above)
  VectorX constraint_multipliers;  // m, y_A (sign convention above)
  QpStatus status = QpStatus::kNumericalError;
  int iterations = 0;    // backend-specific count (active-set changes / interior-point steps)
  double objective = 0;  // 1/2 x^T H x + g^T x at x
  // kInfeasible only: true if the multipliers hold a Farkas certificate y,
  // i.e. A^T y_A + y_b = 0 and sum_i (max(-y_i, 0) lo_i - max(y_i, 0) up_i) > 0
  // over bounds and rows, which proves that no x satisfies the constraints.
  bool has_certificate = false;
};

// A QP backend. Setup() preallocates for a size; Solve() with the same sizes
// then reuses that memory (backend-specific guarantees in each header).
class QpSolver {
 public:
  virtual ~QpSolver() = default;

  virtual std::string_view name() const = 0;
  // Prepares workspaces for n variables and m general rows.
  virtual void Setup(int num_variables, int num_constraints) = 0;
  // Solves the problem; fills solution and returns solution.status.
  virtual QpStatus Solve(const QpProblem& problem, QpSolution& solution) = 0;
  // Human-readable reason for the last status ("" or "optimal" when fine).
  virtual std::string_view last_message() const = 0;
};

}  // namespace rcmik
