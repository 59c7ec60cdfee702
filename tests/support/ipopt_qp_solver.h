// Reference QP backend: Ipopt 3.11 (Debian 12 package coinor-ipopt, primal-
// dual interior point with MUMPS) driven through a TNLP with the exact
// Hessian H, constant Jacobian A, tight tolerances and no bound relaxation.
//
// Why Ipopt and not NLopt: Ipopt returns bound and constraint multipliers
// (needed to check KKT conditions and to compare multipliers) and reports
// infeasibility; NLopt's SLSQP returns neither multipliers nor a reliable
// infeasibility status. Ipopt is slow (milliseconds per solve) and allocates;
// it is a trustworthy reference for tests and benchmarks, not a real-time
// backend.
//
// Multipliers are converted to the rcmik convention (qp_problem.h):
// y_b = z_U - z_L and y_A = lambda (Ipopt's grad f + J^T lambda - z_L + z_U = 0).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "rcmik/solvers/qp/qp_problem.h"

namespace rcmik {

class IpoptQpSolver final : public QpSolver {
 public:
  // Tolerances marked "relative" are multiplied by the data scale
  // max(1, max|H_ij|, max|g_i|, max|A_ij|) before they are passed to Ipopt.
  struct Options {
    // Ipopt "tol" (overall scaled NLP error), relative.
    double tolerance = 1e-12;
    // Ipopt "constr_viol_tol": absolute constraint violation accepted.
    double constraint_violation_tolerance = 1e-11;
    // Ipopt "dual_inf_tol", relative.
    double dual_infeasibility_tolerance = 1e-12;
    // Ipopt "compl_inf_tol", relative.
    double complementarity_tolerance = 1e-12;
    // All four Ipopt "acceptable_*" tolerances (absolute; Ipopt's defaults
    // would accept points far from optimal).
    double acceptable_tolerance = 1e-9;
    // Ipopt "max_iter" (these QPs converge in < 100 when Ipopt can solve them).
    int max_iterations = 500;
    // Ipopt "print_level" (0: silent).
    int print_level = 0;
  };

  IpoptQpSolver() : IpoptQpSolver(Options{}) {}
  explicit IpoptQpSolver(const Options& options);
  ~IpoptQpSolver() override;
  IpoptQpSolver(const IpoptQpSolver&) = delete;
  IpoptQpSolver& operator=(const IpoptQpSolver&) = delete;

  std::string_view name() const override { return "ipopt"; }
  // Nothing to preallocate beyond Ipopt's own (re)allocation per solve.
  void Setup(int num_variables, int num_constraints) override;
  QpStatus Solve(const QpProblem& problem, QpSolution& solution) override;
  std::string_view last_message() const override { return message_; }

  const Options& options() const { return options_; }

 private:
  struct Impl;
  Options options_;
  std::unique_ptr<Impl> impl_;
  std::string message_ = "not solved";
};

}  // namespace rcmik
