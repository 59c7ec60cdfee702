// The one plugin interface of every IK solver family.
//
// A solver is created by name from the registry (rcmik/solvers/registry.h), set up
// once for a chain (all of a differential solver's allocation happens
// there; the NLP libraries allocate as they solve), then asked to Solve one
// path point at a time from a seed. Solve is the same for every solver (the
// non-virtual interface): it validates, times, iterates q <- q + qdot dt with
// the solver's Step until the pose and RCM errors are under tolerance or the
// iteration / time budget runs out, keeps q inside the joint limits, and
// re-verifies the returned q by forward kinematics. Solvers that solve a
// whole point at once (the NLP backends) override DoSolve instead of DoStep.
//
// The differential iteration (DoSolve's default, docs/manipulability.md) runs
// in three phases so that the manipulability optimisation never keeps a point
// from converging:
//   1. correct: steps with the optimisation off until the pose and RCM
//      errors are under tolerance (the "without optimization" solver) or,
//      with the optimisation on, until a step has brought them within
//      kHandoverBand tolerances (early in the budgets: kHandoverBudget);
//   2. optimise: at most manipulability_steps steps with it on, whose
//      objective target is scaled by a trust region (objective_scale(),
//      starting where the last point of a path left it: Solve; with a
//      secant model of the objective's curvature for solvers that use one,
//      objective_curvature(), carried along the path with it),
//      each tried whole, then scaled back (NextStepFraction) until m rises,
//      no task error leaves a band of kOptimisationBand tolerances and no
//      inequality (a distance constraint) is violated by more than it was or
//      than its tolerance; it ends when a step does not raise m to first
//      order, when no such step exists or when m stalls;
//   3. correct again; if that fails, phase 1's q is returned (corrected on
//      first if phase 1 handed over before converging).
// In phases 1 and 3 a step after which the RCM is undefined (the shaft
// frames coincide: a joint between them, e.g. an insertion joint, at the
// value where they meet) is halved back toward where it started, at most
// kMaxBacktracks times, before the point ends `stalled` where that step
// started (numerical_error only where the RCM was undefined before any
// step); so is one
// after which an inequality (a distance constraint) is violated by more
// than its tolerance and than before the step (the step's linearised
// constraint holds only to first order: wqp's whole steps, pulled by a pose
// they could not reach, had crossed a plane by 24 mm), which is then taken
// as the last halving left it.
// For a solver with strict priorities (strict_priorities()), phases 1 and 3
// keep the top (RCM) level's step whole and scale the rest of the step back
// (halving, down to none of it) until the RCM error stays under
// max(its current value, kPriorityBand tolerances) or the step converges (the
// largest error ratio falls to kNewtonProgress of its value), or, while the
// levels below keep falling from step to step, halving shrank the RCM's
// excess by kSecondOrderShrink (a second-order drift): a lower-priority
// task that cannot be met (a pose the RCM does not allow) can then not drag
// the RCM with it, and the point ends `stalled` once the errors stop falling.
// Before that, the rest's lower shares are cut from the bottom up, each
// halved down to none (LevelStep): the soft levels' (first_soft_level(), a
// posture), kept only in a step that converges, so that a soft task never
// holds back the tasks above it; then that of each blocking level k > 1,
// kept while the levels above it stay in their bands and converge as if
// alone or, near their tolerances, while level k's own error falls, so that
// a conflict at level k never drags the levels above it (docs/
// manipulability.md, "Levels below level 2"). A point
// that ends unconverged then takes up to kHoldSteps steps of the blocking
// levels but the lowest (with three or more), then as many of the top level
// alone, so that its RCM error is back under tolerance where the RCM can be
// met (such a Solve may overrun max_time_ms and max_iterations by those
// steps, which its iteration count includes).
// The corner escape: a point whose phase 1 ends `stalled` at a q with joints
// within kHeldLimitFraction of their range from a limit (a local minimum of
// the errors that those limits hold, e.g. a corner that the optimisation of
// the points before drove the arm into) is corrected once more from its seed
// with each of those joints at least kLimitEscapeFraction of its range
// inside that limit; if that does not converge, the first attempt is
// returned, its iterations counted. A point it converges says so in its
// message (tests/data/random16_helix_rcm.yaml: hqp had converged 23 of its
// 40 points with the optimisation on, now 40; docs/manipulability.md).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rcmik/problems/ik_problem.h"
#include "rcmik/solvers/secant_model.h"

namespace rcmik {

enum class SolveStatus {
  kConverged,       // pose error < max_error and RCM error < rcm_error_max
  kMaxIterations,   // iteration budget spent
  kTimeBudget,      // max_time_ms spent
  kInfeasible,      // the step QP was proven infeasible (a certificate), or an NLP
                    // backend ended at a local minimum of its constraint violation:
                    // an unreachable target, or one reachable only from another start
  kNumericalError,  // non-finite values, singular shaft, solver breakdown
  kStalled,         // no progress for a while: a local minimum of a lower-priority
                    // task (e.g. a pose the RCM does not allow); not converged
  kFallback,        // tolerances met by the restoration fallback
                    // (rcmik/solvers/restoration.h) after the backend's own solve
                    // stopped, or at the q where a time or iteration budget ran
                    // out; the objective was not optimised; not `converged`
};
std::string_view ToString(SolveStatus status);
// The tolerances are met: converged, or by the restoration fallback.
inline bool MetTolerances(SolveStatus status) {
  return status == SolveStatus::kConverged || status == SolveStatus::kFallback;
}
// Every status, in declaration order (for reports that list all of them).
inline constexpr SolveStatus kAllSolveStatuses[] = {
    SolveStatus::kConverged,  SolveStatus::kMaxIterations,  SolveStatus::kTimeBudget,
    SolveStatus::kInfeasible, SolveStatus::kNumericalError, SolveStatus::kStalled,
    SolveStatus::kFallback};

// Outcome of one control cycle.
enum class StepStatus { kOk, kInfeasible, kNumericalError };

// What phase 2 carries from one point of a path to the next, as the path
// carries the seed (TrackPath; docs/manipulability.md).
struct OptimisationState {
  // The trust region (IkSolver::objective_scale()), in (0, 1].
  double objective_scale = 1.0;
  // The secant model of the objective's curvature (SecantModel), for a
  // solver that uses one (IkSolver::objective_curvature()); empty otherwise.
  SecantModel curvature;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kNumericalError;
  VectorX q;                    // final configuration (always finite, within limits)
  int iterations = 0;           // Steps taken (or NLP iterations)
  double solve_time_us = 0.0;   // wall clock of Solve
  double pose_error = 0.0;      // |Log6(X_BE^-1 X_BEd)| at q, recomputed by FK
  double rcm_error = 0.0;       // m at q, recomputed by FK (0 without RCM)
  double manipulability = 0.0;  // m(q), 6 x n
  int limit_clamps = 0;         // steps that left the joint limits (> 1e-9) and were clamped
  // Smallest clearance over the stack's distance tasks and constraints at q
  // (distance minus min, m; negative: violated), +inf without any.
  double min_clearance = 0.0;
  // The solver's own final q (before Solve's final clamp) was outside the
  // joint limits by more than 1e-9; q itself has been clamped back.
  bool limit_violation = false;
  // The clock (max_time_ms, or a wrapper's budget) decided a stage of this
  // solve short of ending it: phase 2 stopped, the handover to it refused,
  // an NLP retry or stage skipped, or the status is time_budget. Such a
  // point's q may differ from run to run and between machines; a point
  // without it is decided by the iterations alone.
  bool clock_cut = false;
  // Where phase 2 left its state (OptimisationState): the start for the
  // next point of a path (Solve's `start`). The one it started from if
  // phase 2 did not run.
  OptimisationState optimisation;
  const char* message = "";  // static text explaining a failure
};

class IkSolver {
 public:
  virtual ~IkSolver() = default;
  virtual std::string_view name() const = 0;

  // Prepares the solver for a chain and a task stack (rcmik/problems/stack.h);
  // without one, the paper's tasks in the solver's default_layout(). Throws
  // InputError if the settings are invalid, `rcm`'s frames are not two
  // frames of the chain in order or its trocar is not finite, the stack was
  // built for another chain (Stack::chain_links), has no level or an empty
  // one, an entry without a task or with a weight, gain or tolerance out of
  // range, holds the rcm task without `rcm` or not on its shaft links, lacks
  // it with `rcm`, or the solver cannot take it (CheckStack). `model` must
  // outlive the solver.
  void Setup(const Model& model, const std::optional<RcmGeometry>& rcm,
             const SolverSettings& settings, const std::optional<Stack>& stack = std::nullopt);

  // Capability: empty if this solver can run `stack`, else why not (named
  // task, kind or level). Setup refuses such a stack with that message.
  virtual std::string CheckStack(const Stack& /*stack*/) const { return {}; }
  // The layout of the paper's tasks when the scenario gives no stack.
  virtual StackLayout default_layout() const { return StackLayout::kTwoLevel; }

  // Solves one path point to tolerance from `seed` (n joint values; one
  // outside the limits is clamped onto them first). Never throws on
  // numerical failure: the status says what happened; a seed of the wrong
  // size or not finite, a target not finite or not a rigid transform
  // (rotation within 1e-6 of orthonormal with det 1) end numerical_error
  // without a step. Throws InputError before Setup. A differential solver
  // (hqp, hqp3, wqp, nsp, and restarts or races of them only) does not
  // allocate once `result` has been through a Solve of it
  // (solver_allocation_test); the NLP backends do, inside their libraries
  // (a helper counted per solve on kc2_helix_rcm: nlopt 1, ceres about
  // 1,040, ipopt about 5,270), and so do restarts and races with them.
  // `start` is the state phase 2 starts from: a path passes the last
  // point's SolveResult::optimisation, as it passes its q as the seed
  // (TrackPath). Without it (or with a scale outside (0, 1], or a model of
  // another size) phase 2 starts afresh: tau = 1, which asks for the
  // objectives' whole gain K_r, and no curvature model. `start` may be
  // &result.optimisation. A Solve does not depend on the solves before it
  // (OnSolveStart), except for ipopt's, which starts from the multipliers of
  // the last one that ended at an optimum (IpoptOptions::warm_start): its
  // answer to one (target, seed) may depend on their order, on an
  // unreachable target as far as another local minimum of the violation.
  void Solve(const Pose& X_BEd, const Eigen::Ref<const VectorX>& seed, SolveResult& result,
             const OptimisationState* start = nullptr);

  // The trocar of the following solves (a moving trocar, RcmSpec::TrocarAt);
  // no effect without an RCM. Throws InputError for a non-finite trocar or
  // before Setup.
  void SetTrocar(const Vector3& p_trocar_B);

  // One control cycle at q: writes qdot. Evaluates the problem at q first.
  // Throws InputError before Setup or if q or qdot has the wrong size; a
  // target not finite or not a rigid transform (as Solve's) gets qdot = 0
  // and kNumericalError.
  StepStatus Step(const Pose& X_BEd, const Eigen::Ref<const VectorX>& q, Eigen::Ref<VectorX> qdot);

  // The problem definition (immutable after Setup) and this solver's own
  // evaluation of it at the last q it evaluated. Throw InputError before Setup.
  const IkProblem& problem() const {
    if (problem_ == nullptr) RequireSetup("problem()");
    return *problem_;
  }
  const IkEvaluation& evaluation() const {
    if (evaluation_ == nullptr) RequireSetup("evaluation()");
    return *evaluation_;
  }
  const SolverSettings& settings() const { return problem().settings(); }

  // For solvers that run other solvers (restarts, racing: rcmik/solvers/global/):
  // this solver's time budget (TimeBudgetExceeded, and so every backend's
  // clock check) also runs out once `outer`'s does or once *stop is true, so
  // that an inner solve ends with its wrapper's budget and a race can stop its
  // other members. Either may be null (the default: neither). outer's check
  // is called from this solver's thread; both must outlive its solves.
  void ShareBudget(const IkSolver* outer, const std::atomic<bool>* stop) {
    outer_ = outer;
    stop_ = stop;
  }
  // ... and the iteration budget of the following Solves: at most `cap`
  // (below settings().max_iterations; <= 0: none), so that a wrapper's
  // attempts share its budget (each gets what the ones before left).
  void CapIterations(int cap) { iteration_cap_ = cap; }
  // The iteration budget of a Solve: max_iterations, or the cap if lower.
  int max_iterations() const {
    const int budget = settings().max_iterations;
    return iteration_cap_ > 0 && iteration_cap_ < budget ? iteration_cap_ : budget;
  }

  // Capability: a higher-priority task is never traded for a lower one (hqp,
  // hqp3, nsp). A weighted solver (wqp) and the NLP backends say false.
  virtual bool strict_priorities() const { return false; }

  // Phase 2 of the iteration: a step must keep every task error under
  // max(its value before the step, kOptimisationBand x its tolerance); phase
  // 3's Gauss-Newton steps take such errors under tolerance in one or two
  // iterations (docs/manipulability.md).
  static constexpr double kOptimisationBand = 100.0;
  // Phase 1 hands over to phase 2 once a step has brought every task error
  // within this many tolerances (after one Newton step of a normal tracking
  // point; a seed already within them takes that step too): phase 2's steps
  // correct the rest as they optimise, and phase 3 converges.
  static constexpr double kHandoverBand = kOptimisationBand;
  // ... while at most this fraction of the iteration and time budgets is
  // spent (phase 2 stops at half of them): a point that then fails phase 3 is
  // corrected on from the handover, within the budgets' rest.
  static constexpr double kHandoverBudget = 0.25;
  // Phases 1 and 3, strict solvers: the RCM error may grow within a step to
  // max(its value, kPriorityBand x rcm_error_max) (the Newton excursion of a
  // normal tracking step), never further.
  static constexpr double kPriorityBand = 10.0;
  // ... or further, where halving the rest of the step shrank the top's
  // error by this factor or more: an excess second order in the step (a
  // drift shrinks by 4 per halving, a first-order pull by 2) that the top
  // level's next Newton step removes.
  static constexpr double kSecondOrderShrink = 3.0;
  // ... unless the step converges: the largest error ratio over the stack
  // falls to kNewtonProgress of its value (a Newton step's second-order RCM
  // excursion, 50-100 tolerances for a 9 mm path step on KC-2, is then
  // corrected by the next step; an unmet pose cannot keep halving it).
  static constexpr double kNewtonProgress = 0.5;
  static constexpr int kHoldSteps = 10;
  // A step is scaled back at most until this fraction of its length remains.
  static constexpr double kMinStepFraction = 1.0 / 1024.0;
  // Phase 2 scales a rejected trial back by a factor in [kMinShrink, 1/2].
  static constexpr double kMinShrink = 0.1;
  // Phases 1 and 3 end `stalled` after kStallWindow steps whose best error
  // (max of pose and RCM errors over their tolerances) fell by less than
  // the fraction kStallProgress.
  static constexpr int kStallWindow = 50;
  // Phases 1 and 3: halvings of a step after which the RCM is undefined or
  // an inequality is violated further.
  static constexpr int kMaxBacktracks = 10;
  static constexpr double kStallProgress = 1e-2;
  // Phase 2 ends once a step raises log m by less than this (m then climbs
  // on at the next path point, which starts from this one's q).
  static constexpr double kMinLogManipulabilityGain = 3e-5;
  // The corner escape (header): a joint within this fraction of its range
  // from a limit at a stalled q is held there ...
  static constexpr double kHeldLimitFraction = 1e-2;
  // ... and the escape's seed has it at least this fraction inside.
  static constexpr double kLimitEscapeFraction = 0.25;
  // The corner escape's seed: `seed` with each joint of finite range that is
  // held at a limit at `q_stalled` moved inside it as above, into `escape`
  // (sized as seed); false if that moves no joint.
  static bool LimitEscapeSeed(const Model& model, const VectorX& seed, const VectorX& q_stalled,
                              VectorX& escape);

 protected:
  // Called at the end of Setup, with problem() and evaluation() ready: size
  // the workspaces.
  virtual void DoSetup() = 0;
  // Called by SetTrocar after the evaluation's trocar moved (solvers that run
  // other solvers forward it).
  virtual void OnTrocar(const Vector3& /*p_trocar_B*/) {}
  // Called by Solve before DoSolve: a solver that warm-starts its steps from
  // the ones before forgets them here, so that a Solve does not depend on
  // the solves before it.
  virtual void OnSolveStart() {}
  // The stack given to Setup (nullopt: the solver's default arrangement).
  const std::optional<Stack>& given_stack() const { return given_stack_; }
  // qdot for the problem as evaluated at the current q (evaluation() is fresh).
  virtual StepStatus DoStep(Eigen::Ref<VectorX> qdot) = 0;
  // The default iterates DoStep; override to solve a point at once. Must set
  // result.q, iterations and status (kConverged is re-checked afterwards).
  virtual void DoSolve(const Pose& X_BEd, SolveResult& result);

  // The solver's evaluation workspace, for a DoSolve that evaluates itself.
  IkEvaluation& mutable_evaluation() { return *evaluation_; }
  bool TimeBudgetExceeded() const;
  // Whether DoStep is to include the manipulability task in this step: the
  // optimisation phase of Solve, or Step with manipulability on.
  bool optimising() const { return optimising_; }
  // The fraction of each objective task's target (its gain K_r, eq. 13)
  // that DoStep asks for: phase 2's trust region; 1 outside it.
  double objective_scale() const { return objective_scale_; }
  // While optimising, the secant model of -Hess of the objectives' weighted
  // sum (SecantModel) if the solver uses one (UsesObjectiveCurvature) and
  // it has learnt any curvature; else null.
  const SecantModel* objective_curvature() const {
    return optimising_ && uses_curvature_ && !curvature_.empty() ? &curvature_ : nullptr;
  }
  // Capability: the solver reads objective_curvature() (set at the end of
  // Setup, after DoSetup); phase 2 keeps the model only then.
  virtual bool UsesObjectiveCurvature() const { return false; }
  // After DoStep, a strict solver writes the qdot of its levels 0..k alone
  // (the rest of DoStep's qdot lies in their null space; k = 0: the top,
  // RCM, level) and returns true; false for k >= the last level it solved
  // or if it has no such split (one level, soft priorities).
  virtual bool LevelStep(int /*k*/, Eigen::Ref<VectorX> /*qdot_levels*/) const { return false; }
  // The first of the last levels whose tasks all leave convergence alone (a
  // posture, objectives: StackTask::blocks_convergence()); the number of
  // levels if the last one has a blocking task.
  int first_soft_level() const { return first_soft_level_; }

 private:
  // Phases 1 and 3: steps with the optimisation off until converged or a
  // budget, error or stall; sets result.status and returns false. Returns
  // true instead (status not set) at a q whose largest error ratio is at
  // most handover_ratio (> 0), with the inequalities met and the RCM defined.
  bool Correct(const Pose& X_BEd, SolveResult& result, double handover_ratio = 0.0);
  // Steps of the top level alone until the RCM error is under half its
  // tolerance (at most kHoldSteps), after HoldUpperLevels.
  void HoldTopLevel(const Pose& X_BEd, SolveResult& result);
  // With three or more blocking levels: steps of the blocking levels but the
  // lowest (LevelStep) until each is under half its tolerance, while each
  // step lowers their largest error ratio (at most kHoldSteps).
  void HoldUpperLevels(const Pose& X_BEd, SolveResult& result);
  // The stack the solver runs: a given one as the solver arranges it.
  virtual Stack Arrange(Stack stack) const { return stack; }
  // Phase 2's next trial fraction after the trial at `alpha` was rejected
  // (safeguarded interpolation, Nocedal & Wright sec. 3.5): within
  // [kMinShrink, 1/2] alpha, at most the maximiser of the parabola of m
  // through m0 with `slope` (grad(m) . step) and the trial's `gain`
  // m - m0, and at most the fraction that brings the error ratio to the
  // band, given the trial's ratio over the band and errors growing as
  // alpha^2. `valid`: the trial's errors and m are defined.
  static double NextStepFraction(double alpha, bool valid, double gain, double slope,
                                 double band_ratio);
  // Phase 2: the optimisation steps; leaves result.q at the last accepted one.
  void Optimise(const Pose& X_BEd, SolveResult& result);
  // Phase 2's model from the objectives' gradients at q (the last Evaluate).
  void UpdateCurvature(const VectorX& q);
  // result.optimisation from the trust region and the model.
  void SaveOptimisationState(double objective_scale, SolveResult& result) const;
  // Runs DoStep at the problem's current evaluation and writes the step
  // qdot dt (capped by max_step) into step_; counts the iteration. With
  // `split`, also the top level's part into top_step_ (step_ then holds the
  // rest) and returns in max_alpha the largest share of the rest that keeps
  // the whole step within max_step; false if the solver has no top level.
  // With `cuts` as well, the shares of the rest that the guard of Correct
  // cuts first go into the columns of cut_steps_, in the order they are
  // cut: the soft levels' (first_soft_level() on) as one, then each
  // blocking level's below level 1, from the last up (LevelStep).
  StepStatus ComputeStep(SolveResult& result, bool split, bool& has_top, double& max_alpha,
                         bool cuts = false);
  // After a split ComputeStep: the largest share of the rest, without the
  // parts cut_ of the columns of cut_steps_, that keeps the whole step
  // within max_step (0 if the top level's step alone reaches it).
  double MaxRestFraction() const;
  // q (+ top_step_ if with_top) + alpha (step_ - sum_j cut_j cut_steps_.col(j)),
  // clamped to the limits, into q_trial_; true if clamped.
  bool TrialPoint(const VectorX& q, double alpha, bool with_top = false);
  // q_trial_ clamped to the joint limits; true if it left them (kLimitSlack).
  bool ClampTrial();
  // qdot dt, capped by max_step (infinity norm), into step_.
  void CappedStep(const VectorX& qdot);
  // At the last Evaluate, levels from..k-1 within level_limits_.
  bool LevelsWithinBands(int k, int from = 0) const;
  // At the last Evaluate, levels 1..k-1 each under its tolerance or at
  // kNewtonProgress of its error ratio at the step's start (as if alone).
  bool LevelsConvergeAlone(int k) const;
  // At the last Evaluate, levels 1..k-1 each within kPriorityBand tolerances.
  bool LevelsNear(int k) const;
  // Less than `fraction` of the iteration and time budgets spent; where the
  // time (or a wrapper's budget) says no, sets result.clock_cut.
  bool BudgetLeft(SolveResult& result, double fraction) const;
  // Throws InputError naming `call` if Setup has not run.
  void RequireSetup(const char* call) const;

  std::unique_ptr<const IkProblem> problem_;
  std::unique_ptr<IkEvaluation> evaluation_;  // of *problem_
  std::optional<Stack> given_stack_;
  VectorX qdot_, step_, top_step_, level_step_, q_trial_, q_converged_;
  VectorX q_step_start_;  // Correct: where the last step started
  // DoSolve: the seed, the first attempt's q and the corner escape's seed.
  VectorX q_seed_, q_first_, q_escape_;
  // The guard's shares of the rest (ComputeStep with cuts), one per column,
  // cut_[j] of each taken out, cut_levels_[j] the first level in it.
  MatrixX cut_steps_;
  VectorX cut_;
  std::vector<int> cut_levels_;
  int num_cuts_ = 0;
  // Correct's band for each level's error ratio, max(its value,
  // kPriorityBand), and the value, at the start of a step.
  std::vector<double> level_limits_, level_ratios_;
  std::vector<double> best_level_ratios_;  // Correct's stall test, per level
  bool top_capped_ = false;                // the last split step's top level reached max_step alone
  int first_soft_level_ = 0;
  bool optimising_ = false;
  double objective_scale_ = 1.0;
  double initial_objective_scale_ = 1.0;  // from Solve's start
  SecantModel curvature_;                 // phase 2's, from Solve's start
  bool uses_curvature_ = false;           // UsesObjectiveCurvature(), after Setup
  VectorX objective_gradient_;            // of the objectives' weighted sum
  std::chrono::steady_clock::time_point start_;
  const IkSolver* outer_ = nullptr;          // ShareBudget
  const std::atomic<bool>* stop_ = nullptr;  // ShareBudget
  int iteration_cap_ = 0;                    // CapIterations
};

}  // namespace rcmik
