#include "rcmik/solvers/nlp/nlopt_solver.h"

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

namespace rcmik {
namespace {
constexpr double kXtolRel = 1e-10;
constexpr double kFtolRel = 1e-12;
// The objective is scaled so that its gradient at the start is at most this
// (infinity norm), as Ipopt's gradient-based scaling does (its
// nlp_scaling_max_gradient, 100): SLSQP's first quasi-Newton model is the
// identity, so its first step is the gradient itself, and an objective of
// weight 1e6 had stopped at the seed after one evaluation, `converged` with
// m unchanged (a helper's sweep). Scaling f leaves the NLP's optimum as it is.
// (Measured on the 17 data files, manipulability on and off: their gradients
// stay under 10, so every run there is as before.)
constexpr double kMaxObjectiveGradient = 100.0;
}  // namespace

NloptSolver::NloptSolver() = default;
NloptSolver::~NloptSolver() = default;

void NloptSolver::SetupBackend() {
  full_.nlp.Setup(mutable_evaluation());
  const int n = full_.nlp.num_variables();
  // SLSQP refuses more equality constraints than variables.
  RequireJointsForEqualities(full_.nlp, "nlopt", "SLSQP needs at least as many joints");
  SetupInstance(full_);
  relaxed_.nlp.Setup(mutable_evaluation(), {}, NlpForm::kRelaxed);
  has_relaxed_ = full_.nlp.num_inequalities() > 0 && relaxed_.nlp.relaxes();
  if (has_relaxed_) SetupInstance(relaxed_);
  x_.assign(n, 0.0);
}

void NloptSolver::SetupInstance(Instance& instance) {
  const PointNlp& nlp = instance.nlp;
  const int n = nlp.num_variables();
  instance.solver = this;
  instance.opt = std::make_unique<nlopt::opt>(nlopt::LD_SLSQP, static_cast<unsigned>(n));
  nlopt::opt& opt = *instance.opt;
  opt.set_lower_bounds(std::vector<double>(nlp.lower().data(), nlp.lower().data() + n));
  opt.set_upper_bounds(std::vector<double>(nlp.upper().data(), nlp.upper().data() + n));
  opt.set_min_objective(&NloptSolver::Objective, &instance);
  if (nlp.num_equalities() > 0) {
    opt.add_equality_mconstraint(&NloptSolver::Equalities, &instance,
                                 std::vector<double>(nlp.num_equalities(), kConstraintTol));
  }
  if (nlp.num_inequalities() > 0) {
    opt.add_inequality_mconstraint(&NloptSolver::Inequalities, &instance,
                                   std::vector<double>(nlp.num_inequalities(), kConstraintTol));
  }
  opt.set_xtol_rel(kXtolRel);
  opt.set_ftol_rel(kFtolRel);
}

PointNlp* NloptSolver::RelaxedNlp() { return has_relaxed_ ? &relaxed_.nlp : nullptr; }

double NloptSolver::Objective(unsigned n, const double* x, double* grad, void* data) {
  Instance& instance = *static_cast<Instance*>(data);
  NloptSolver& self = *instance.solver;
  ++self.evaluations_;
  if (!instance.nlp.Evaluate(x)) {
    self.evaluation_failed_ = true;
    instance.opt->force_stop();
    if (grad) std::fill(grad, grad + n, 0.0);
    return std::numeric_limits<double>::max();
  }
  if (self.TimeBudgetExceeded()) instance.opt->force_stop();
  if (grad) Eigen::Map<VectorX>(grad, n) = instance.objective_scale * instance.nlp.gradient();
  return instance.objective_scale * instance.nlp.objective();
}

bool NloptSolver::EvaluateFor(Instance& instance, unsigned m, double* result, unsigned n,
                              const double* x, double* grad) {
  if (instance.nlp.Evaluate(x)) return true;
  instance.solver->evaluation_failed_ = true;
  instance.opt->force_stop();
  std::fill(result, result + m, 0.0);
  if (grad) std::fill(grad, grad + m * n, 0.0);
  return false;
}

// NLopt wants grad[i * n + j] = d c_i / d x_j (row-major m x n).
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void NloptSolver::Equalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                             void* data) {
  Instance& instance = *static_cast<Instance*>(data);
  if (!EvaluateFor(instance, m, result, n, x, grad)) return;
  Eigen::Map<VectorX>(result, m) = instance.nlp.constraints().head(m);
  if (grad) Eigen::Map<RowMajorMatrix>(grad, m, n) = instance.nlp.constraint_jacobian().topRows(m);
}

void NloptSolver::Inequalities(unsigned m, double* result, unsigned n, const double* x,
                               double* grad, void* data) {
  Instance& instance = *static_cast<Instance*>(data);
  if (!EvaluateFor(instance, m, result, n, x, grad)) return;
  Eigen::Map<VectorX>(result, m) = -instance.nlp.constraints().tail(m);
  if (grad) {
    Eigen::Map<RowMajorMatrix>(grad, m, n) = -instance.nlp.constraint_jacobian().bottomRows(m);
  }
}

void NloptSolver::RunBackend(const Pose& X_BEd, SolveResult& result) { Run(full_, X_BEd, result); }

void NloptSolver::RunRelaxed(const Pose& X_BEd, SolveResult& result) {
  Run(relaxed_, X_BEd, result);
}

void NloptSolver::Run(Instance& instance, const Pose& X_BEd, SolveResult& result) {
  PointNlp& nlp = instance.nlp;
  nlopt::opt& opt = *instance.opt;
  evaluations_ = 0;
  evaluation_failed_ = false;
  result.message = "";
  if (!StartNlp(nlp, X_BEd, result)) return;
  const double gradient = nlp.gradient().lpNorm<Eigen::Infinity>();
  instance.objective_scale =
      gradient > kMaxObjectiveGradient ? kMaxObjectiveGradient / gradient : 1.0;
  Eigen::Map<VectorX>(x_.data(), nlp.num_variables()) = result.q;
  // The point's budget (plus the objective callback's TimeBudgetExceeded check).
  opt.set_maxtime(std::max(1e-4, 1e-3 * settings().max_time_ms));
  opt.set_maxeval(backend_iterations());
  double f = 0.0;
  nlopt::result code = nlopt::FAILURE;
  const char* failure = nullptr;
  try {
    code = opt.optimize(x_, f);
  } catch (const nlopt::forced_stop&) {
    code = nlopt::FORCED_STOP;
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt::ROUNDOFF_LIMITED;
  } catch (const std::bad_alloc&) {
    failure = "NLopt ran out of memory";
  } catch (const std::invalid_argument&) {
    failure = "NLopt rejected its arguments";
  } catch (const std::runtime_error&) {
    code = nlopt::FAILURE;  // e.g. an inconsistent SLSQP subproblem
  }
  result.iterations = evaluations_;
  const Eigen::Map<const VectorX> x(x_.data(), nlp.num_variables());
  if (x.allFinite()) result.q = x;
  if (failure != nullptr) {
    result.status = SolveStatus::kNumericalError;
    result.message = failure;
    return;
  }
  // The verdict is the constraint check at the returned point (the relaxed
  // NLP: its own rows).
  const bool feasible = nlp.Evaluate(result.q.data()) &&
                        (&instance == &full_ ? nlp.Converged() : nlp.ConstraintsMet());
  switch (code) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
    case nlopt::ROUNDOFF_LIMITED:
      Finished(feasible, "SLSQP stopped at a point that violates a task or constraint of the stack",
               result);
      return;
    // A stop by a budget is never a convergence, even at a feasible point:
    // SLSQP did not finish optimising (DoSolve may then fall back).
    case nlopt::MAXEVAL_REACHED:
      result.status = SolveStatus::kMaxIterations;
      return;
    case nlopt::MAXTIME_REACHED:
      result.status = SolveStatus::kTimeBudget;
      return;
    case nlopt::FORCED_STOP:
      if (evaluation_failed_) {
        result.status = SolveStatus::kNumericalError;
        result.message = "the NLP could not be evaluated (non-finite values or an undefined task)";
      } else {
        result.status = SolveStatus::kTimeBudget;  // the objective callback's clock check
      }
      return;
    default:
      Finished(feasible, "SLSQP failed (inconsistent linearised constraints)", result);
      return;
  }
}

}  // namespace rcmik
