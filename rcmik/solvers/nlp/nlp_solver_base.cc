#include "rcmik/solvers/nlp/nlp_solver_base.h"

namespace rcmik {

std::string NlpSolverBase::CheckStack(const Stack& stack) const {
  for (std::size_t k = 0; k < stack.levels.size(); ++k) {
    for (std::size_t i = 0; i < stack.levels[k].size(); ++i) {
      const Task& task = *stack.levels[k][i].task;
      if (task.kind() == TaskKind::kObjective && task.rows() != 1) {
        return "tasks[" + std::to_string(k) + "][" + std::to_string(i) + "] '" +
               std::string(task.type()) + "': an objective must have one row";
      }
    }
  }
  return {};
}

void NlpSolverBase::DoSetup() {
  seed_.setZero(problem().num_joints());
  step_.Setup(evaluation());
  restoration_.Setup(mutable_evaluation());
  SetupBackend();
}

StepStatus NlpSolverBase::DoStep(Eigen::Ref<VectorX> qdot) {
  return step_.Compute(evaluation(), qdot);
}

void NlpSolverBase::DoSolve(const Pose& X_BEd, SolveResult& result) {
  seed_ = result.q;
  BeginPoint(X_BEd);
  const auto out_of_time = [this] { return TimeBudgetExceeded(); };
  const auto solve = [&](SolveResult& r) { RunBackend(X_BEd, r); };
  if (FarFromFeasible(X_BEd)) {
    // A start far from feasible costs a local method its whole budget:
    // restore it first with the cheap LM.
    int iterations = 0;
    if (restoration_.Run(X_BEd, result.q, iterations, out_of_time)) {
      restoration_.SolveFromRestored(result, solve, iterations);
      return;
    }
    result.q = seed_;
  }
  RunBackend(X_BEd, result);
  if (result.status == SolveStatus::kConverged || TimeBudgetExceeded() || !CanRetry()) return;
  restoration_.RetryFromRestoredSeed(X_BEd, seed_, result, solve, out_of_time);
}

bool NlpSolverBase::StartNlp(PointNlp& nlp, const Pose& X_BEd, SolveResult& result) const {
  if (!nlp.Reset(X_BEd, seed_, result.q)) {
    result.status = SolveStatus::kNumericalError;
    result.message = "the seed cannot be evaluated (non-finite values or an undefined task)";
    return false;
  }
  if (nlp.Converged() && !nlp.optimising() && nlp.start() == nlp.seed()) {
    result.status = SolveStatus::kConverged;  // the seed is the minimiser of |q - seed|^2
    return false;
  }
  return true;
}

void NlpSolverBase::Finished(bool reached, const char* message, SolveResult& result) {
  if (reached) {
    result.status = SolveStatus::kConverged;
  } else {
    result.status = SolveStatus::kInfeasible;
    result.message = message;
  }
}

}  // namespace rcmik
