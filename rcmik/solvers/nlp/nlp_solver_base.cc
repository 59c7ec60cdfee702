#include "rcmik/solvers/nlp/nlp_solver_base.h"

#include <algorithm>

#include "rcmik/kinematics/input_error.h"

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

void NlpSolverBase::RequireJointsForEqualities(const PointNlp& nlp, const std::string& solver,
                                               const std::string& why) {
  const int n = nlp.num_variables();
  if (nlp.num_equalities() <= n) return;
  throw InputError(solver + ": the chain has " + std::to_string(n) +
                   " joints but the point NLP has " + std::to_string(nlp.num_equalities()) +
                   " equality rows (the stack's equality tasks); " + why);
}

void NlpSolverBase::DoSetup() {
  seed_.setZero(problem().num_joints());
  relaxed_.q.setZero(problem().num_joints());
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
  SolvePoseNlp(X_BEd, result);
  if (MetTolerances(result.status)) return;
  KeepConstraints(X_BEd, result);
  if (MetTolerances(result.status)) return;
  KeepTheSeedIfCloser(X_BEd, result);
}

void NlpSolverBase::KeepTheSeedIfCloser(const Pose& X_BEd, SolveResult& result) {
  // A non-finite q is Solve's to replace (by the seed, as kNumericalError).
  if (!result.q.allFinite() || result.q == seed_) return;
  IkEvaluation& evaluation = mutable_evaluation();
  evaluation.Evaluate(result.q, X_BEd, /*with_tasks=*/false);
  const Shortfall reached = evaluation.shortfall();
  evaluation.Evaluate(seed_, X_BEd, /*with_tasks=*/false);
  if (!(evaluation.shortfall() < reached)) return;
  result.q = seed_;
  result.message =
      "the solve ended farther from the tolerances than its seed, which is returned (the status "
      "says how the solve ended)";
}

void NlpSolverBase::Backend(const Pose& X_BEd, SolveResult& result, int spent, bool relaxed,
                            int cap) {
  backend_iterations_ = std::min(cap, max_iterations() - spent);
  if (backend_iterations_ <= 0) {
    result.iterations = spent;
    result.status = SolveStatus::kMaxIterations;
    result.message = "the iteration budget was spent before the backend's solve";
    return;
  }
  result.iterations = 0;  // a backend that returns early sets none
  if (relaxed) {
    RunRelaxed(X_BEd, result);
  } else {
    RunBackend(X_BEd, result);
  }
  result.iterations += spent;
}

void NlpSolverBase::SolvePoseNlp(const Pose& X_BEd, SolveResult& result) {
  // Every stage takes what the point's iteration budget has left.
  const int budget = max_iterations();
  const auto out_of_time = [this] { return TimeBudgetExceeded(); };
  const auto solve = [&](SolveResult& r, int spent) { Backend(X_BEd, r, spent); };
  int restoration_iterations = 0;  // a failed restoration's, before the first solve
  if (FarFromFeasible(X_BEd)) {
    // A start far from feasible costs a local method its whole budget:
    // restore it first with the cheap LM.
    int iterations = 0;
    if (restoration_.Run(X_BEd, result.q, iterations, out_of_time, budget)) {
      restoration_.SolveFromRestored(result, solve, iterations);
      return;
    }
    restoration_iterations = iterations;
    if (TimeBudgetExceeded()) {
      // The restoration was cut by the clock: nothing is known about the
      // point (not an infeasibility). Its iterate is returned, as a cut
      // backend's is: each LM step lowered the hard rows' residual, the
      // constraints' hinges included (the seed had been returned after
      // hundreds of iterations, a helper's sweep).
      result.iterations = iterations;
      result.status = SolveStatus::kTimeBudget;
      result.message = "the time budget ran out in the restoration; its last iterate is returned";
      return;
    }
    result.q = seed_;
    if (RelaxedNlp() != nullptr) {
      // With inequalities, hard rows the LM cannot meet are most likely a
      // pose the constraints do not allow: the relaxed NLP next (step 4),
      // without the full NLP's budget spent on an infeasible program.
      result.iterations = iterations;
      result.status = SolveStatus::kInfeasible;
      result.message = "the restoration did not meet the stack's hard rows";
      return;
    }
  }
  // The first solve from the seed takes at most half of the budget, so that
  // a failed one leaves the retry from a restored seed the other half (as
  // phase 2 of the differential solvers stops at half of theirs).
  Backend(X_BEd, result, restoration_iterations, /*relaxed=*/false,
          CanRetry() ? (budget + 1) / 2 : budget);
  if (result.status == SolveStatus::kConverged || !CanRetry()) return;
  if (TimeBudgetExceeded()) {
    result.clock_cut = true;  // no retry: the clock decided
    return;
  }
  restoration_.RetryFromRestoredSeed(X_BEd, seed_, result, solve, out_of_time, budget);
}

void NlpSolverBase::KeepConstraints(const Pose& X_BEd, SolveResult& result) {
  PointNlp* relaxed = RelaxedNlp();
  if (relaxed == nullptr) return;
  if (CanRetry() && TimeBudgetExceeded()) result.clock_cut = true;  // no relaxed NLP
  if (!TimeBudgetExceeded() && CanRetry()) {
    relaxed_.q = seed_;
    Backend(X_BEd, relaxed_, result.iterations, /*relaxed=*/true);
    result.iterations = relaxed_.iterations;
    if (relaxed->Evaluate(relaxed_.q.data()) && relaxed->ConstraintsMet()) {
      result.q = relaxed_.q;
      if (relaxed_.status != SolveStatus::kConverged) {
        result.status = relaxed_.status;
        result.message =
            "the relaxed NLP (the pose in least squares) did not finish; its last point keeps the "
            "RCM and the constraints";
      } else if (relaxed->Converged()) {
        // The pose is reached after all: the full NLP from there.
        if (TimeBudgetExceeded()) {
          result.clock_cut = true;
        } else {
          Backend(X_BEd, result, result.iterations);
        }
        if (result.status != SolveStatus::kConverged) {
          if (result.status == SolveStatus::kTimeBudget) result.clock_cut = true;
          result.q = relaxed_.q;
          result.status = SolveStatus::kFallback;
          result.message =
              "the relaxed NLP (the pose in least squares) reached the pose; the objective was "
              "not optimised";
        }
      } else {
        result.status = SolveStatus::kInfeasible;
        // Most likely a pose the constraints do not allow; a local solve
        // of the least squares cannot prove it.
        result.message =
            "the pose NLP failed and the relaxed NLP (the pose in least squares, the RCM and "
            "the constraints held) ended short of the pose";
      }
      return;
    }
  }
  // No relaxed point (the budget, a failure): never return a q that crosses
  // a constraint the seed keeps.
  if (!relaxed->Reset(X_BEd, seed_, result.q) || relaxed->InequalitiesMet()) return;
  if (relaxed->Evaluate(seed_.data()) && relaxed->InequalitiesMet()) {
    result.q = seed_;
    result.message =
        "the solve ended at a point that crosses a constraint: returned the seed, which keeps "
        "them";
  }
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
