#include "rcmik/solvers/nlp/nlopt_solver.h"

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "rcmik/kinematics/input_error.h"

namespace rcmik {
namespace {
constexpr double kXtolRel = 1e-10;
constexpr double kFtolRel = 1e-12;
}  // namespace

NloptSolver::NloptSolver() = default;
NloptSolver::~NloptSolver() = default;

void NloptSolver::SetupBackend() {
  nlp_.Setup(mutable_evaluation());
  const int n = nlp_.num_variables();
  if (nlp_.num_equalities() > n) {
    // SLSQP refuses more equality constraints than variables.
    throw InputError("nlopt: the chain has " + std::to_string(n) +
                     " joints but the point NLP has " + std::to_string(nlp_.num_equalities()) +
                     " equality rows (the stack's equality tasks); SLSQP needs at least as many "
                     "joints");
  }
  opt_ = std::make_unique<nlopt::opt>(nlopt::LD_SLSQP, static_cast<unsigned>(n));
  opt_->set_lower_bounds(std::vector<double>(nlp_.lower().data(), nlp_.lower().data() + n));
  opt_->set_upper_bounds(std::vector<double>(nlp_.upper().data(), nlp_.upper().data() + n));
  opt_->set_min_objective(&NloptSolver::Objective, this);
  if (nlp_.num_equalities() > 0) {
    opt_->add_equality_mconstraint(&NloptSolver::Equalities, this,
                                   std::vector<double>(nlp_.num_equalities(), kConstraintTol));
  }
  if (nlp_.num_inequalities() > 0) {
    opt_->add_inequality_mconstraint(&NloptSolver::Inequalities, this,
                                     std::vector<double>(nlp_.num_inequalities(), kConstraintTol));
  }
  opt_->set_xtol_rel(kXtolRel);
  opt_->set_ftol_rel(kFtolRel);
  x_.assign(n, 0.0);
}

double NloptSolver::Objective(unsigned n, const double* x, double* grad, void* data) {
  auto* self = static_cast<NloptSolver*>(data);
  ++self->evaluations_;
  if (!self->nlp_.Evaluate(x)) {
    self->evaluation_failed_ = true;
    self->opt_->force_stop();
    if (grad) std::fill(grad, grad + n, 0.0);
    return std::numeric_limits<double>::max();
  }
  if (self->TimeBudgetExceeded()) self->opt_->force_stop();
  if (grad) Eigen::Map<VectorX>(grad, n) = self->nlp_.gradient();
  return self->nlp_.objective();
}

bool NloptSolver::EvaluateFor(unsigned m, double* result, unsigned n, const double* x,
                              double* grad) {
  if (nlp_.Evaluate(x)) return true;
  evaluation_failed_ = true;
  opt_->force_stop();
  std::fill(result, result + m, 0.0);
  if (grad) std::fill(grad, grad + m * n, 0.0);
  return false;
}

// NLopt wants grad[i * n + j] = d c_i / d x_j (row-major m x n).
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void NloptSolver::Equalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                             void* data) {
  auto* self = static_cast<NloptSolver*>(data);
  if (!self->EvaluateFor(m, result, n, x, grad)) return;
  Eigen::Map<VectorX>(result, m) = self->nlp_.constraints().head(m);
  if (grad) Eigen::Map<RowMajorMatrix>(grad, m, n) = self->nlp_.constraint_jacobian().topRows(m);
}

void NloptSolver::Inequalities(unsigned m, double* result, unsigned n, const double* x,
                               double* grad, void* data) {
  auto* self = static_cast<NloptSolver*>(data);
  if (!self->EvaluateFor(m, result, n, x, grad)) return;
  Eigen::Map<VectorX>(result, m) = -self->nlp_.constraints().tail(m);
  if (grad) {
    Eigen::Map<RowMajorMatrix>(grad, m, n) = -self->nlp_.constraint_jacobian().bottomRows(m);
  }
}

void NloptSolver::RunBackend(const Pose& X_BEd, SolveResult& result) {
  evaluations_ = 0;
  evaluation_failed_ = false;
  result.message = "";
  if (!StartNlp(nlp_, X_BEd, result)) return;
  Eigen::Map<VectorX>(x_.data(), nlp_.num_variables()) = result.q;
  // The point's budget (plus the objective callback's TimeBudgetExceeded check).
  opt_->set_maxtime(std::max(1e-4, 1e-3 * settings().max_time_ms));
  opt_->set_maxeval(settings().max_iterations);
  double f = 0.0;
  nlopt::result code = nlopt::FAILURE;
  const char* failure = nullptr;
  try {
    code = opt_->optimize(x_, f);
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
  const Eigen::Map<const VectorX> x(x_.data(), nlp_.num_variables());
  if (x.allFinite()) result.q = x;
  if (failure != nullptr) {
    result.status = SolveStatus::kNumericalError;
    result.message = failure;
    return;
  }
  // The verdict is the constraint check at the returned point.
  const bool feasible = nlp_.Evaluate(result.q.data()) && nlp_.Converged();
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
