// `ipopt`: the path point's NLP (rcmik/solvers/nlp/point_nlp.h: the stack's
// equality tasks as g(q) = 0, its inequality tasks and constraints as
// g(q) >= 0, i.e. g bounds [0, +inf), the joint limits as variable bounds)
// solved with the interior-point method of Ipopt (3.11, MUMPS).
//
// Options set in SetupBackend (the defaults of IpoptOptions below;
// docs/nlp_solvers.md has the profile that chose them):
//   print_level 0, sb yes (silent); Initialize("") (no ipopt.opt is read);
//   hessian_approximation exact, the Hessian of the Lagrangian from forward
//     differences of its analytic gradient (PointNlp::LagrangianHessian;
//     the kinematics layer has no second derivatives of m, Log6 or p_rcm),
//     or limited-memory with limited_memory_max_history (Hessian::kLimitedMemory);
//   mu_strategy monotone (adaptive with adaptive_mu), mu_init 1e-7;
//   tol 1e-6, constr_viol_tol 1e-9, acceptable_iter 0 (no acceptable stop);
//   bound_push = bound_frac = 1e-8 (keep the start instead of pushing it
//     1e-2 into the interior);
//   min_refinement_steps 0, constr_mult_init_max 0 (MUMPS calls are costly);
//   warm_start_init_point yes with warm_start_bound_push / bound_frac /
//     slack_bound_push / slack_bound_frac 1e-8: the multipliers of the last
//     solve that ended at an optimum (warm_start);
//   max_iter from max_iterations; max_cpu_time 1e9 (off: Ipopt 3.11 measures
//     it from the IpoptData's creation, which ReOptimizeTNLP keeps); the
//     budget is the wall clock of IkSolver (max_time_ms), checked in
//     intermediate_callback, which stops Ipopt.
// One IpoptApplication and TNLP per point NLP (the full one; on a stack with
// inequalities also the relaxed one, nlp_solver_base.h step 4); the first
// solve of each is OptimizeTNLP (Setup's warm-up, WarmUp), every later one
// ReOptimizeTNLP.
//
// Globalisation as for the other NLP backends (rcmik/solvers/nlp/nlp_solver_base.h),
// with far starts restored first: a seed violating the constraints by more
// than Restoration::kFarStart (from a far start Ipopt spends its whole
// budget in its own restoration phase). A restored point that Ipopt's own
// solve from it does not improve to convergence is returned as kFallback.
// On a stack with inequalities, a point the constraints keep from its pose
// is solved again as the relaxed NLP (nlp_solver_base.h step 4).
//
// ApplicationReturnStatus -> SolveStatus:
//   Solve_Succeeded, Solved_To_Acceptable_Level, Feasible_Point_Found,
//   Search_Direction_Becomes_Too_Small: kConverged if the returned point meets
//     the stack's tolerances, else kInfeasible;
//   Infeasible_Problem_Detected, Restoration_Failed: kInfeasible (e.g.
//     levels that conflict: the NLP has no priorities);
//   Maximum_Iterations_Exceeded: kMaxIterations;
//   Maximum_CpuTime_Exceeded, User_Requested_Stop (the time budget): kTimeBudget;
//   everything else (diverging iterates, invalid numbers, step computation
//   errors, internal errors, exceptions): kNumericalError.
#pragma once

#include <memory>

#include "rcmik/solvers/nlp/nlp_solver_base.h"

namespace rcmik {

// The measured choices (docs/nlp_solvers.md, bench/nlp_benchmark.cc); the
// defaults are the chosen configuration.
struct IpoptOptions {
  // kDifferences: the Hessian of the Lagrangian from forward differences of
  // its analytic gradient (PointNlp::LagrangianHessian); kLimitedMemory:
  // Ipopt's L-BFGS approximation (3-4x more instructions per point, mostly
  // MUMPS calls for the low-rank update).
  enum class Hessian { kDifferences, kLimitedMemory };
  Hessian hessian = Hessian::kDifferences;
  bool adaptive_mu = false;  // mu_strategy adaptive instead of monotone
  // Initial barrier parameter: small, since the start is the previous
  // point's optimum (Ipopt's default 0.1 costs 2-3 barrier iterations).
  double mu_init = 1e-7;
  double tol = 1e-6;  // Ipopt's optimality tolerance (constr_viol_tol is 1e-9)
  // Start from the previous converged solve's multipliers.
  bool warm_start = true;
  int limited_memory_max_history = 6;  // Ipopt's default
  // The filter's bound on the constraint violation, theta_max = theta_max_fact
  // max(1, theta(start)) (Wachter and Biegler 2006, sec. 2.3; Ipopt's default
  // 1e4): a path point starts near the constraints (the last point's q), and
  // under the default Ipopt took a 2.4 rad Newton step that left them by 1.6
  // and never came back (a helper's sweep: a prismatic extension whose optimum
  // is at its bound 0, 0 of 30 points converged; with 0.1 all 30, and on the
  // 17 data files the same converged counts and avg m).
  double theta_max_fact = 0.1;
};

// Thread safety: every call into Ipopt in the process (set-up, solve, the
// end of a solver) takes one process-wide lock, since the sequential MUMPS
// that Debian's Ipopt factorises with keeps process-wide state; ipopt
// solvers in several threads therefore solve one at a time, and a solve's
// wait for the lock counts against its max_time_ms.
class IpoptSolver final : public NlpSolverBase {
 public:
  explicit IpoptSolver(const IpoptOptions& options = {});
  ~IpoptSolver() override;
  std::string_view name() const override { return "ipopt"; }

  class Tnlp;  // the Ipopt::TNLP (ipopt_solver.cc)
  struct Instance;
  struct Impl;

 protected:
  void SetupBackend() override;
  bool FarFromFeasible(const Pose& X_BEd) override;
  void RunBackend(const Pose& X_BEd, SolveResult& result) override;
  bool CanRetry() const override;
  PointNlp* RelaxedNlp() override;
  void RunRelaxed(const Pose& X_BEd, SolveResult& result) override;

 private:
  friend class Tnlp;
  // Setup's throw-away solve (kWarmUpIterations iterations on the chain's own
  // pose at q = 0 clamped into the limits): the first OptimizeTNLP of an
  // application pays for Ipopt's and MUMPS' first allocations and the first
  // execution of their code (page faults of the shared libraries, lazy
  // symbol binding), measured at ~7 ms more than a later solve of the same
  // size on the 12-joint iiwa (docs/nlp_solvers.md), which the first path
  // point then paid within its 10 ms budget. Every path point is solved with
  // ReOptimizeTNLP afterwards.
  void WarmUp(Instance& instance, PointNlp& nlp);
  static constexpr int kWarmUpIterations = 3;
  // The application of `nlp` with the options above, warmed up.
  void SetupInstance(Instance& instance, PointNlp& nlp);
  // One solve of `nlp` from result.q (RunBackend, RunRelaxed).
  void Run(Instance& instance, PointNlp& nlp, const Pose& X_BEd, SolveResult& result);

  IpoptOptions options_;
  PointNlp nlp_;
  PointNlp relaxed_nlp_;  // NlpForm::kRelaxed, used if has_relaxed_
  bool has_relaxed_ = false;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rcmik
