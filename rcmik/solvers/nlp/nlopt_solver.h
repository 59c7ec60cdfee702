// `nlopt`: the path point's NLP (rcmik/solvers/nlp/point_nlp.h) solved with
// NLopt's SLSQP (LD_SLSQP, dense BFGS SQP of Kraft).
//
// Joint limits are the variable bounds; the stack's equality rows (the RCM's
// 2, the pose's 6, ...) are one vector equality constraint
// (add_equality_mconstraint) and its inequality rows (distance constraints,
// ...) one vector inequality constraint (add_inequality_mconstraint, in
// NLopt's convention fc(q) = -c(q) <= 0), both with tolerance
// kConstraintTol per row; xtol_rel / ftol_rel stop the iteration once the
// point is feasible; maxtime is the time budget left of max_time_ms and
// maxeval the scenario's max_iterations. NLopt's exceptions are caught and
// mapped onto SolveStatus: SUCCESS and the tolerance stops are kConverged
// if the point meets the stack's tolerances (else kInfeasible);
// MAXEVAL_REACHED is kMaxIterations and MAXTIME_REACHED / the clock's
// FORCED_STOP kTimeBudget even at a feasible point (the optimisation did
// not finish). One nlopt::opt per point NLP: the full one and, on a stack
// with inequalities, the relaxed one (nlp_solver_base.h step 4). Started
// from the seed (no far-start restoration);
// globalisation in rcmik/solvers/nlp/nlp_solver_base.h; every returned point is
// re-verified by forward kinematics.
#pragma once

#include <memory>
#include <vector>

#include "rcmik/solvers/nlp/nlp_solver_base.h"

namespace nlopt {
class opt;
}

namespace rcmik {

class NloptSolver final : public NlpSolverBase {
 public:
  NloptSolver();
  ~NloptSolver() override;
  std::string_view name() const override { return "nlopt"; }

  // Per-row tolerance of the constraints (pose rows in rad / m, RCM and
  // distance rows in m): 6 rows at 1e-7 keep |e| below 2.5e-7, far under
  // max_error.
  static constexpr double kConstraintTol = 1e-7;

 protected:
  void SetupBackend() override;
  void RunBackend(const Pose& X_BEd, SolveResult& result) override;
  PointNlp* RelaxedNlp() override;
  void RunRelaxed(const Pose& X_BEd, SolveResult& result) override;

 private:
  // A point NLP and its SLSQP instance (the callbacks' data).
  struct Instance {
    NloptSolver* solver = nullptr;
    PointNlp nlp;
    std::unique_ptr<nlopt::opt> opt;
    double objective_scale = 1.0;  // Run's, of f and its gradient (kMaxObjectiveGradient)
  };
  void SetupInstance(Instance& instance);
  void Run(Instance& instance, const Pose& X_BEd, SolveResult& result);

  static double Objective(unsigned n, const double* x, double* grad, void* data);
  // The equality rows c_eq, and the inequality rows as -c_in (<= 0).
  static void Equalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                         void* data);
  static void Inequalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                           void* data);
  // Evaluates the NLP at x for a constraint callback; false (result and
  // grad zeroed, the optimisation stopped) if it cannot be evaluated.
  static bool EvaluateFor(Instance& instance, unsigned m, double* result, unsigned n,
                          const double* x, double* grad);

  Instance full_, relaxed_;
  bool has_relaxed_ = false;
  std::vector<double> x_;
  int evaluations_ = 0;
  bool evaluation_failed_ = false;
};

}  // namespace rcmik
