// What the three NLP backends (`ipopt`, `nlopt`, `ceres`) share (issue 12
// item 8): setup of the restoration and of the linearised Step, the
// solve-a-point-at-once DoSolve with its restoration-and-retry fallback, the
// capability check of the stack, and the status of a solve that the backend
// says has finished.
//
// DoSolve (every backend):
//   1. the seed is the centre of the regularisation (seed());
//   2. if the backend restores far starts (FarFromFeasible: `ipopt`,
//      `ceres`) and the seed violates the hard rows by more than
//      Restoration::kFarStart, the Restoration (rcmik/solvers/restoration.h) runs
//      first and the backend solves from the restored point (kFallback at
//      the restored point if that solve does not converge); if the clock
//      cuts the restoration, its last iterate (each LM step lowers the hard
//      rows' residual) is returned as kTimeBudget; if the
//      restoration fails on a stack with inequalities, step 4 follows at
//      once (hard rows the LM cannot meet from there are most likely a pose
//      the constraints do not allow; the full NLP would spend the budget on
//      its infeasibility);
//   3. else the backend solves from the seed (RunBackend); if that fails
//      with budget left (a local method can stall far from the target, e.g.
//      on a first path point 2.8 rad from q0), the restoration runs from the
//      seed and the backend solves again from the restored, feasible point,
//      still regularised toward the seed. If that second solve fails, the
//      restored point itself is returned with status kFallback (it meets the
//      tolerances, but the objective was not optimised and the backend itself
//      did not converge; `message` says how the backend's solve from it
//      ended); if the restoration fails, the first attempt's status stands;
//   4. a point still neither kConverged nor kFallback, on a stack with
//      inequalities (KeepConstraints; ipopt, nlopt): the constraints keep
//      the pose from being reached, or the backend failed. With budget left
//      the backend solves the relaxed NLP (point_nlp.h, NlpForm::kRelaxed:
//      the pose in least squares, the RCM, the constraints and the limits
//      hard) from the seed; if its point holds those rows it is returned:
//      kInfeasible (the pose is not reached) if the relaxed NLP was solved;
//      if it reached the pose after all, the backend's full solve from
//      there (kConverged, or that point as kFallback); else the relaxed
//      solve's own status (a budget). If it does not
//      hold them and the point returned so far violates an inequality that
//      the seed keeps, the seed is returned (status unchanged, `message`
//      says so). So a returned q crosses a constraint by more than its
//      tolerance only if the seed did and the budget ran out or the relaxed
//      NLP failed;
//   5. a point still neither kConverged nor kFallback returns the seed
//      instead if the seed is closer to an answer (IkEvaluation::shortfall,
//      the ranking of the restarts), status unchanged and `message` saying
//      so: an interior-point or penalty iterate cut by a budget, or one that
//      gave up the RCM for the pose, can be far worse than where the point
//      started (ipopt had returned the shaft 0.15-0.36 m off the trocar where
//      the seed kept it; a helper's sweep).
//
// The stack: every backend builds its problem from IkProblem::stack(); the
// NLP has no priorities (rcmik/solvers/nlp/point_nlp.h). CheckStack here accepts
// every task kind (ipopt, nlopt); a backend that cannot take some task
// overrides it (ceres: no inequalities but the joint limits).
#pragma once

#include <limits>

#include "rcmik/solvers/nlp/point_nlp.h"
#include "rcmik/solvers/restoration.h"
#include "rcmik/solvers/solver.h"

namespace rcmik {

class NlpSolverBase : public IkSolver {
 public:
  std::string CheckStack(const Stack& stack) const override;

 protected:
  // Sizes the shared pieces, then SetupBackend.
  void DoSetup() final;
  virtual void SetupBackend() = 0;
  StepStatus DoStep(Eigen::Ref<VectorX> qdot) final;
  void DoSolve(const Pose& X_BEd, SolveResult& result) final;

  // Called first by DoSolve, with seed() set (e.g. a clock, the seed's m).
  virtual void BeginPoint(const Pose& /*X_BEd*/) {}
  // Whether the seed is to be restored before the backend's first solve
  // (the default: never).
  virtual bool FarFromFeasible(const Pose& /*X_BEd*/) { return false; }
  // One solve of the backend from result.q (regularised toward seed()):
  // sets result.q, iterations (at most backend_iterations()), status and
  // message.
  virtual void RunBackend(const Pose& X_BEd, SolveResult& result) = 0;
  // Whether a failed first solve is retried from a restored point (false:
  // e.g. the backend could not be initialised).
  virtual bool CanRetry() const { return true; }
  // The backend's relaxed NLP (NlpForm::kRelaxed), or null: no inequality
  // rows, nothing to relax, or a backend without one (ceres).
  virtual PointNlp* RelaxedNlp() { return nullptr; }
  // One solve of the relaxed NLP from result.q, as RunBackend (kConverged:
  // solved with its constraint rows met).
  virtual void RunRelaxed(const Pose& /*X_BEd*/, SolveResult& /*result*/) {}

  // Starts a point NLP from result.q: false (with result set) if the start
  // cannot be evaluated, or if it is already the minimiser (feasible, no
  // objective terms, start = seed: kConverged).
  bool StartNlp(PointNlp& nlp, const Pose& X_BEd, SolveResult& result) const;
  // The status of a solve the backend reports as finished (an optimum, a
  // tolerance stop): kConverged if the point meets the stack's tolerances
  // (`reached`), else kInfeasible with `message`.
  static void Finished(bool reached, const char* message, SolveResult& result);

  const VectorX& seed() const { return seed_; }
  Restoration& restoration() { return restoration_; }
  // The iterations the running RunBackend / RunRelaxed may take: what the
  // point's max_iterations leaves after the solves before it (> 0).
  int backend_iterations() const { return backend_iterations_; }

  // Throws InputError (for CheckStack's refusal at set-up) if `nlp` has more
  // equality rows than joints, which the backend `solver` cannot take
  // (`why`; the rows may be dependent, as a position and a pose level).
  static void RequireJointsForEqualities(const PointNlp& nlp, const std::string& solver,
                                         const std::string& why);

 private:
  void SolvePoseNlp(const Pose& X_BEd, SolveResult& result);         // steps 2-3
  void KeepConstraints(const Pose& X_BEd, SolveResult& result);      // step 4
  void KeepTheSeedIfCloser(const Pose& X_BEd, SolveResult& result);  // step 5
  // RunBackend (or, `relaxed`, RunRelaxed) with the budget max_iterations
  // leaves after `spent` iterations, at most `cap`; none left:
  // kMaxIterations without a solve. result.iterations is then `spent` plus
  // the backend's own: the one place that adds the stages' counts.
  void Backend(const Pose& X_BEd, SolveResult& result, int spent, bool relaxed = false,
               int cap = std::numeric_limits<int>::max());

  VectorX seed_;
  SolveResult relaxed_;  // KeepConstraints' solve
  LinearisedStep step_;
  Restoration restoration_;
  int backend_iterations_ = 0;
};

}  // namespace rcmik
