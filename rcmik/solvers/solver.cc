#include "rcmik/solvers/solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/number.h"
#include "rcmik/tasks/rcm_task.h"

namespace rcmik {
namespace {

// DoSolve: the message of a point that the corner escape converged (solver.h).
constexpr const char* kEscapeMessage =
    "converged from the seed moved off the joint limits at which the first correction stalled";
// A step that leaves the limits by more than this counts as a limit clamp.
constexpr double kLimitSlack = 1e-9;
// The first problem `check(entry, where)` finds over the stack's entries,
// named "level k, task i" or "constraint j"; empty if none.
template <typename Check>
std::string FirstEntryProblem(const Stack& stack, const Check& check) {
  for (std::size_t k = 0; k < stack.levels.size(); ++k) {
    for (std::size_t i = 0; i < stack.levels[k].size(); ++i) {
      const std::string where = "level " + std::to_string(k) + ", task " + std::to_string(i);
      if (std::string message = check(stack.levels[k][i], where); !message.empty()) {
        return message;
      }
    }
  }
  for (std::size_t j = 0; j < stack.constraints.size(); ++j) {
    if (std::string message = check(stack.constraints[j], "constraint " + std::to_string(j));
        !message.empty()) {
      return message;
    }
  }
  return {};
}

// A stack given to Setup against Setup's other arguments, as BuildStack
// checks a scenario's: at least one level, none empty, and the rcm task
// exactly when an RCM is given, on its shaft. Without these a solve
// "converged" on a stack with nothing to solve, without the RCM that the
// evaluation then measured, or on a trocar at the base origin.
std::string CheckStackArguments(const Stack& stack, const Model& model,
                                const std::optional<RcmGeometry>& rcm) {
  if (stack.levels.empty()) return "the stack has no level: nothing to solve";
  if (!stack.chain_links.empty() && stack.chain_links != ChainLinks(model)) {
    return "the stack was built for another chain (" + std::to_string(stack.chain_links.size()) +
           " frames, " + stack.chain_links.front() + " ... " + stack.chain_links.back() +
           ") than Setup's (" + std::to_string(model.num_frames()) + " frames, " +
           model.base_link() + " ... " + model.tip_link() + ")";
  }
  // A stack put together by hand: each entry a task, weight, gain and tolerance.
  const auto check_entry = [](const StackTask& t, const std::string& where) -> std::string {
    if (t.task == nullptr) return where + " holds no task";
    const std::string named = where + " ('" + std::string(t.task->type()) + "')";
    if (!(std::isfinite(t.weight) && t.weight > 0.0)) {
      return named + ": the weight must be finite and > 0";
    }
    if (!(std::isfinite(t.gain) && t.gain >= 0.0)) {
      return named + ": the gain must be finite and >= 0";
    }
    if (!(t.tolerance > 0.0)) return named + ": the tolerance must be > 0 (+inf: never blocks)";
    return {};
  };
  const RcmTask* rcm_task = nullptr;
  for (std::size_t k = 0; k < stack.levels.size(); ++k) {
    if (stack.levels[k].empty()) return "level " + std::to_string(k) + " of the stack is empty";
    for (const StackTask& t : stack.levels[k]) {
      if (const auto* r = dynamic_cast<const RcmTask*>(t.task.get())) rcm_task = r;
    }
  }
  if (std::string message = FirstEntryProblem(stack, check_entry); !message.empty()) {
    return message;
  }
  // BuildStack's order rules, for a stack put together by hand (a helper's
  // sweep: an equality among the constraints had been held as c >= 0 per
  // row, a pose below a posture stalled at 0.19).
  if (std::string message = StackOrderProblem(
          stack,
          [](int k, int i) { return "level " + std::to_string(k) + ", task " + std::to_string(i); },
          [](int j) { return "constraint " + std::to_string(j); });
      !message.empty()) {
    return message;
  }
  const auto link = [&](int frame) { return model.frames()[static_cast<std::size_t>(frame)].link; };
  if (rcm && rcm_task == nullptr) {
    return "an RCM is given but no level holds the 'rcm' task: points would converge without "
           "it (add rcm to a level, or give no RCM)";
  }
  if (!rcm && rcm_task != nullptr) {
    return "the stack holds the 'rcm' task but no RCM (trocar and shaft) is given to Setup";
  }
  if (rcm &&
      (rcm_task->pre_frame() != rcm->pre_frame || rcm_task->post_frame() != rcm->post_frame)) {
    const int frames = static_cast<int>(model.frames().size());
    const bool on_chain = rcm_task->pre_frame() < frames && rcm_task->post_frame() < frames;
    return "the 'rcm' task's shaft (" +
           (on_chain ? link(rcm_task->pre_frame()) + " -> " + link(rcm_task->post_frame())
                     : std::string("frames of another chain")) +
           ") is not the RCM's given to Setup (" + link(rcm->pre_frame) + " -> " +
           link(rcm->post_frame) + ")";
  }
  return {};
}

// A step corrects the fraction gain x dt of an equality's error (J qdot =
// -K_r c, q <- q + qdot dt) and lets an inequality's clearance shrink by the
// fraction damper x dt (J qdot >= -damper c). At 1 a step is Newton's; beyond
// it each step overshoots: the error changes sign and falls only by the
// factor |1 - gain x dt| (kc2_helix_rcm at 20 points, hqp, unclocked: 12
// iterations per point at 1, 16 at 1.5, 54 at 1.9, 3400 at 1.999; wqp lost the RCM by 1 cm
// at 1.99; dt = 2 stalled every point of kc1_helix_rcm), and an inequality
// may be crossed. Objectives ask a rate, not a fraction.
// The inequalities' error ratio a step from the evaluated q may reach: their
// value there or their tolerance, whichever is larger (a step may not
// violate a constraint further, phases 1-3).
double InequalityLimit(const IkEvaluation& evaluation) {
  return std::max(evaluation.inequality_error_ratio(), 1.0);
}

std::string CheckStepFractions(const Stack& stack, double dt) {
  const auto check = [&](const StackTask& t, const std::string& where) -> std::string {
    const double fraction = t.gain * dt;
    const std::string named = where + " ('" + std::string(t.task->type()) + "'): its ";
    if (t.task->kind() == TaskKind::kEquality && !(fraction <= 1.0)) {
      return named + "gain x dt is " + FormatNumber(t.gain) + " x " + FormatNumber(dt) +
             ": each step would overshoot its error (1 is a Newton step); keep gain "
             "(solver.gains.K_r1 for rcm, K_r2 for the pose tasks, 1 for posture) x dt <= 1";
    }
    if (t.task->kind() == TaskKind::kInequality && !(fraction <= 1.0)) {
      return named + "damper x dt is " + FormatNumber(t.gain) + " x " + FormatNumber(dt) +
             ": a step could cross the constraint; keep damper x dt <= 1";
    }
    return {};
  };
  return FirstEntryProblem(stack, check);
}

// Finite, a rotation (IsRotation) with |det R - 1| within its tolerance too,
// and a last row [0 0 0 1]: a target Solve and Step take.
bool IsRigid(const Pose& X) {
  const Matrix3 R = X.linear();
  return X.matrix().allFinite() &&
         X.matrix().row(3).isApprox(Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0), 0.0) && IsRotation(R) &&
         std::abs(R.determinant() - 1.0) <= kRotationTolerance;
}
}  // namespace

std::string_view ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kTimeBudget:
      return "time_budget";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kNumericalError:
      return "numerical_error";
    case SolveStatus::kStalled:
      return "stalled";
    case SolveStatus::kFallback:
      return "fallback";
  }
  return "unknown";
}

void IkSolver::Setup(const Model& model, const std::optional<RcmGeometry>& rcm,
                     const SolverSettings& settings, const std::optional<Stack>& stack) {
  if (const std::string message = settings.Validate(); !message.empty()) {
    throw InputError(std::string(name()) + ": solver." + message);
  }
  // An RcmGeometry set by hand (FromLinks checks its own): frame indices out
  // of the chain had crashed Setup or converged 0.58 m off (a helper's sweep).
  if (rcm) {
    if (!(rcm->pre_frame >= 0 && rcm->pre_frame < rcm->post_frame &&
          rcm->post_frame < model.num_frames())) {
      throw InputError(std::string(name()) + ": the RCM's shaft frames (" +
                       std::to_string(rcm->pre_frame) + ", " + std::to_string(rcm->post_frame) +
                       ") are not two frames of the chain in order, 0 <= pre < post < " +
                       std::to_string(model.num_frames()) + " (RcmGeometry::FromLinks)");
    }
    if (!rcm->p_trocar_B.allFinite()) {
      throw InputError(std::string(name()) + ": the RCM's trocar is not finite");
    }
    // A geometry of another chain: its indices name other links here (a
    // helper's sweep: the shaft became pitch_link_1 - pitch_link_2, converged).
    const auto link = [&](int frame) { return model.frames()[frame].link; };
    if ((!rcm->pre_link.empty() && link(rcm->pre_frame) != rcm->pre_link) ||
        (!rcm->post_link.empty() && link(rcm->post_frame) != rcm->post_link)) {
      throw InputError(std::string(name()) + ": the RCM was built for another chain: its shaft '" +
                       rcm->pre_link + "' - '" + rcm->post_link + "' is '" + link(rcm->pre_frame) +
                       "' - '" + link(rcm->post_frame) +
                       "' on this one (RcmGeometry::FromLinks on this chain)");
    }
  }
  Stack tasks;
  if (stack) {
    if (const std::string message = CheckStackArguments(*stack, model, rcm); !message.empty()) {
      throw InputError(std::string(name()) + ": " + message);
    }
    tasks = Arrange(*stack);
  } else {
    const std::string shaft_from = rcm ? model.frames()[rcm->pre_frame].link : "";
    const std::string shaft_to = rcm ? model.frames()[rcm->post_frame].link : "";
    tasks = PaperStack(model, shaft_from, shaft_to, settings, default_layout());
  }
  if (const std::string message = CheckStepFractions(tasks, settings.dt); !message.empty()) {
    throw InputError(std::string(name()) + ": " + message);
  }
  if (const std::string message = CheckStack(tasks); !message.empty()) {
    throw InputError(std::string(name()) + ": " + message);
  }
  given_stack_ = stack;
  evaluation_.reset();
  problem_ = std::make_unique<const IkProblem>(model, rcm, settings, std::move(tasks));
  // The soft levels: the last ones, with no task that blocks convergence.
  const Stack& arranged = problem_->stack();
  first_soft_level_ = arranged.num_levels();
  while (first_soft_level_ > 0 &&
         std::none_of(arranged.levels[first_soft_level_ - 1].begin(),
                      arranged.levels[first_soft_level_ - 1].end(),
                      [](const StackTask& t) { return t.blocks_convergence(); })) {
    --first_soft_level_;
  }
  evaluation_ = std::make_unique<IkEvaluation>(*problem_);
  const int n = model.num_joints();
  qdot_.setZero(n);
  step_.setZero(n);
  top_step_.setZero(n);
  level_step_.setZero(n);
  const int levels = arranged.num_levels();
  cut_steps_.setZero(n, std::max(levels - 1, 1));
  cut_.setZero(cut_steps_.cols());
  cut_levels_.assign(cut_steps_.cols(), 0);
  num_cuts_ = 0;
  level_limits_.assign(levels, 0.0);
  level_ratios_.assign(levels, 0.0);
  best_level_ratios_.assign(levels, 0.0);
  q_trial_.setZero(n);
  q_converged_.setZero(n);
  q_step_start_.setZero(n);
  q_seed_.setZero(n);
  q_first_.setZero(n);
  q_escape_.setZero(n);
  curvature_.Resize(n);
  objective_gradient_.setZero(n);
  DoSetup();
  uses_curvature_ = settings.objective_curvature && UsesObjectiveCurvature();
}

bool IkSolver::TimeBudgetExceeded() const {
  if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) return true;
  if (outer_ != nullptr && outer_->TimeBudgetExceeded()) return true;
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  return elapsed_ms > settings().max_time_ms;
}

void IkSolver::Solve(const Pose& X_BEd, const Eigen::Ref<const VectorX>& seed, SolveResult& result,
                     const OptimisationState* start) {
  start_ = std::chrono::steady_clock::now();
  RequireSetup("Solve");
  const Model& model = problem_->model();
  // Read before result is written: start may be &result.optimisation.
  const double scale = start != nullptr ? start->objective_scale : 1.0;
  initial_objective_scale_ = scale > 0.0 && scale <= 1.0 ? scale : 1.0;
  if (uses_curvature_ && start != nullptr && start->curvature.size() == model.num_joints()) {
    curvature_ = start->curvature;
  } else {
    curvature_.Clear();
  }
  SaveOptimisationState(initial_objective_scale_, result);
  result.q.resize(model.num_joints());
  result.iterations = 0;
  result.limit_clamps = 0;
  result.limit_violation = false;
  result.clock_cut = false;
  result.message = "";
  const bool seed_ok = seed.size() == model.num_joints() && seed.allFinite();
  const bool target_ok = IsRigid(X_BEd);
  if (!seed_ok || !target_ok) {
    // Never move: a valid seed comes back as it is (clamped to the limits).
    if (seed_ok) {
      result.q = seed;
    } else {
      result.q.setZero();
    }
    result.status = SolveStatus::kNumericalError;
    result.message = !seed_ok ? "the seed is not finite or has the wrong size"
                     : X_BEd.matrix().allFinite()
                         ? "the target is not a rigid transform (its rotation not orthonormal "
                           "with determinant 1 within 1e-6, or its last row not [0 0 0 1])"
                         : "the target is not finite";
  } else {
    // Start inside the limits: a seed outside them is clamped first.
    result.q = seed.cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());
    OnSolveStart();
    DoSolve(X_BEd, result);
    // Checked on the solver's own q, before the final clamp below.
    result.limit_violation =
        result.q.allFinite() && (((model.lower_limits() - result.q).maxCoeff() > kLimitSlack) ||
                                 ((result.q - model.upper_limits()).maxCoeff() > kLimitSlack));
  }

  // Never return a non-finite q or one outside the limits.
  if (!result.q.allFinite()) {
    if (seed.size() == model.num_joints() && seed.allFinite()) {
      result.q = seed;
    } else {
      result.q.setZero();
    }
    result.status = SolveStatus::kNumericalError;
    result.message = "the solver produced a non-finite configuration";
  }
  result.q = result.q.cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());

  // Re-verify the returned q by forward kinematics.
  evaluation_->Evaluate(result.q, X_BEd, /*with_tasks=*/false);
  result.pose_error = evaluation_->pose_error();
  result.rcm_error = evaluation_->rcm_error();
  result.manipulability = evaluation_->manipulability();
  result.min_clearance = evaluation_->min_clearance();
  // kConverged and kFallback both claim the tolerances; no other status but
  // kNumericalError may leave the RCM undefined.
  if (evaluation_->has_rcm() && !evaluation_->rcm_valid()) {
    if (result.status != SolveStatus::kNumericalError) {
      result.status = SolveStatus::kNumericalError;
      result.message =
          "the shaft frames coincide at the returned configuration: the RCM is undefined";
    }
  } else if (result.status == SolveStatus::kConverged && !evaluation_->Converged()) {
    result.status = SolveStatus::kNumericalError;
    result.message = "the solver reported convergence that forward kinematics does not confirm";
  } else if (result.status == SolveStatus::kFallback && !evaluation_->Converged()) {
    result.status = SolveStatus::kNumericalError;
    result.message = "the fallback point does not meet the tolerances by forward kinematics";
  } else if ((result.status == SolveStatus::kTimeBudget ||
              result.status == SolveStatus::kMaxIterations) &&
             evaluation_->Converged()) {
    // A budget ran out at a q that meets every tolerance (an NLP backend's
    // seed, kept as the closer answer, when the target is the seed's pose):
    // the tolerances are met, the solve was not finished. (ipopt had said
    // time_budget on a loaded machine at a point 4e-12 from its target; a
    // helper's sweep.)
    result.clock_cut = result.clock_cut || result.status == SolveStatus::kTimeBudget;
    result.message = result.status == SolveStatus::kTimeBudget
                         ? "the time budget ran out at a configuration that meets the "
                           "tolerances; the objective was not optimised"
                         : "the iteration budget ran out at a configuration that meets the "
                           "tolerances; the objective was not optimised";
    result.status = SolveStatus::kFallback;
  }
  if (result.status == SolveStatus::kTimeBudget) result.clock_cut = true;
  result.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start_).count();
}

bool IkSolver::BudgetLeft(SolveResult& result, double fraction) const {
  if (result.iterations >= fraction * max_iterations()) return false;
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  // ShareBudget: a spent wrapper's budget counts as the clock.
  const bool left = !(stop_ != nullptr && stop_->load(std::memory_order_relaxed)) &&
                    !(outer_ != nullptr && outer_->TimeBudgetExceeded()) &&
                    elapsed_ms <= fraction * settings().max_time_ms;
  if (!left) result.clock_cut = true;
  return left;
}

StepStatus IkSolver::ComputeStep(SolveResult& result, bool split, bool& has_top, double& max_alpha,
                                 bool cuts) {
  const StepStatus status = DoStep(qdot_);
  ++result.iterations;
  num_cuts_ = 0;
  cut_.setZero();
  if (status != StepStatus::kOk) return status;
  if (!qdot_.allFinite()) return StepStatus::kNumericalError;
  const double dt = settings().dt;
  const double max_step = settings().max_step;
  has_top = split && LevelStep(0, top_step_) && top_step_.allFinite();
  max_alpha = 1.0;
  if (!has_top) {
    CappedStep(qdot_);
    return StepStatus::kOk;
  }
  const int levels = problem_->stack().num_levels();
  const int blocking = first_soft_level_;
  // Only a soft level or a third blocking one gives a share to cut.
  if (cuts && ((blocking > 0 && blocking < levels) || blocking > 2)) {
    // The shares Correct cuts first, from the bottom up: the soft levels'
    // (qdot minus that of the blocking levels), then each blocking level's
    // below level 1 (that of levels 0..k minus that of levels 0..k-1).
    // step_ holds the qdot of the levels above the shares taken so far.
    step_ = qdot_;
    auto take_share = [&](int k) {  // levels k and below, out of step_
      if (!LevelStep(k - 1, level_step_) || !level_step_.allFinite()) return false;
      auto share = cut_steps_.col(num_cuts_);
      share = dt * (step_ - level_step_);
      if (share.lpNorm<Eigen::Infinity>() > 0.0) cut_levels_[num_cuts_++] = k;
      step_ = level_step_;
      return true;
    };
    // No soft share if the solver did not solve the soft levels (an
    // objective while not optimising): qdot is then the blocking levels'.
    if (blocking > 0 && blocking < levels) take_share(blocking);
    for (int k = blocking - 1; k >= 2; --k) {
      if (!take_share(k)) break;
    }
  }
  // Top level whole (capped by itself), the rest as a share of max_step.
  step_.noalias() = dt * (qdot_ - top_step_);
  top_step_ *= dt;
  const double top_length = top_step_.lpNorm<Eigen::Infinity>();
  if (top_length > max_step) top_step_ *= max_step / top_length;
  top_capped_ = top_length > max_step;
  max_alpha = MaxRestFraction();
  return StepStatus::kOk;
}

double IkSolver::MaxRestFraction() const {
  if (top_capped_) return 0.0;
  const double max_step = settings().max_step;
  // Largest alpha with |top + alpha rest|_inf <= max_step, per component,
  // the rest without the parts cut_ of the cut shares.
  double max_alpha = 1.0;
  for (Eigen::Index i = 0; i < step_.size(); ++i) {
    double r = step_[i];
    for (int j = 0; j < num_cuts_; ++j) {
      if (cut_[j] > 0.0) r -= cut_[j] * cut_steps_(i, j);
    }
    if (r == 0.0) continue;
    const double bound = (r > 0.0 ? max_step - top_step_[i] : -max_step - top_step_[i]) / r;
    max_alpha = std::min(max_alpha, std::max(0.0, bound));
  }
  return max_alpha;
}

void IkSolver::CappedStep(const VectorX& qdot) {
  const double dt = settings().dt;
  const double max_step = settings().max_step;
  const double length = dt * qdot.lpNorm<Eigen::Infinity>();
  step_.noalias() = ((length > max_step ? max_step / length : 1.0) * dt) * qdot;
}

bool IkSolver::TrialPoint(const VectorX& q, double alpha, bool with_top) {
  q_trial_ = q;
  if (with_top) q_trial_ += top_step_;
  q_trial_.noalias() += alpha * step_;
  for (int j = 0; j < num_cuts_; ++j) {
    if (cut_[j] > 0.0) q_trial_.noalias() -= (alpha * cut_[j]) * cut_steps_.col(j);
  }
  return ClampTrial();
}

bool IkSolver::ClampTrial() {
  const Model& model = problem_->model();
  const bool clamped = ((model.lower_limits() - q_trial_).maxCoeff() > kLimitSlack) ||
                       ((q_trial_ - model.upper_limits()).maxCoeff() > kLimitSlack);
  q_trial_ = q_trial_.cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());
  return clamped;
}

bool IkSolver::LevelsConvergeAlone(int k) const {
  for (int j = 1; j < k; ++j) {
    const double ratio = evaluation_->level_error_ratio(j);
    if (ratio > 1.0 && ratio > kNewtonProgress * level_ratios_[j]) return false;
  }
  return true;
}

bool IkSolver::LevelsNear(int k) const {
  for (int j = 1; j < k; ++j) {
    if (evaluation_->level_error_ratio(j) > kPriorityBand) return false;
  }
  return true;
}

bool IkSolver::LevelsWithinBands(int k, int from) const {
  for (int j = from; j < k; ++j) {
    if (evaluation_->level_error_ratio(j) > level_limits_[j]) return false;
  }
  return true;
}

bool IkSolver::Correct(const Pose& X_BEd, SolveResult& result, double handover_ratio) {
  // The top level is guarded when it is a strict solver's and lower levels exist.
  const bool guard_top = strict_priorities() && problem_->stack().num_levels() > 1;
  optimising_ = false;
  double best_merit = std::numeric_limits<double>::infinity();
  int steps_since_best = 0;
  std::fill(best_level_ratios_.begin(), best_level_ratios_.end(),
            std::numeric_limits<double>::infinity());
  // After a guarded step, the evaluation holds the values (no Jacobians) of
  // the accepted trial, result.q: the tests before the next step need no
  // more, so a point that converges or hands over there skips the Jacobians.
  bool trial_evaluated = false;
  int backtracks = -1;  // of the last step (-1: no step taken yet)
  // The inequalities' error ratio the last step may not exceed.
  double inequality_limit = std::numeric_limits<double>::infinity();
  bool drift_allowed = true;
  // Levels 1 .. levels_in_step - 1 had a share in the last step taken (-1: none yet).
  int levels_in_step = -1;
  for (;;) {
    if (!trial_evaluated) {
      evaluation_->Evaluate(result.q, X_BEd, /*with_tasks=*/true, /*with_objectives=*/false);
    }
    // A step that made the shaft frames coincide (a joint between them at
    // the value where they meet, e.g. an insertion joint at its limit), or
    // that violates an inequality further (header), is halved back toward
    // where it started.
    const bool shaft_lost = evaluation_->has_rcm() && !evaluation_->rcm_valid();
    if ((shaft_lost || evaluation_->inequality_error_ratio() > inequality_limit) &&
        backtracks >= 0 && backtracks < kMaxBacktracks) {
      ++backtracks;
      result.q = 0.5 * (result.q + q_step_start_);
      trial_evaluated = false;
      continue;
    }
    if (evaluation_->Converged()) {
      result.status = SolveStatus::kConverged;
      return false;
    }
    // Only after a step: a seed already within the band (a path step of a
    // few tolerances, a robot of millimetres) takes its correction here, or
    // phase 2's first step is mostly that correction, along which m falls,
    // and the phase ends at once (a helper's sweep: avg m 34 % below the
    // run without the optimisation on a 0.1 m arm).
    const bool stepped = backtracks >= 0;
    if (handover_ratio > 0.0 && stepped && evaluation_->error_ratio() <= handover_ratio &&
        evaluation_->inequality_error_ratio() <= 1.0 &&
        (!evaluation_->has_rcm() || evaluation_->rcm_valid()) &&
        BudgetLeft(result, kHandoverBudget)) {
      return true;
    }
    if (evaluation_->has_rcm() && !evaluation_->rcm_valid()) {
      if (backtracks >= 0) {
        // Halved back kMaxBacktracks times and still closed: the point ends
        // where the step started, where the RCM is defined.
        result.q = q_step_start_;
        result.status = SolveStatus::kStalled;
        result.message =
            "every step toward the target closes the shaft (the RCM undefined); stopped before it";
        return false;
      }
      result.status = SolveStatus::kNumericalError;
      result.message = "the shaft frames coincide: the RCM is undefined";
      return false;
    }
    if (result.iterations >= max_iterations()) {
      result.status = SolveStatus::kMaxIterations;
      break;
    }
    if (TimeBudgetExceeded()) {
      result.status = SolveStatus::kTimeBudget;
      break;
    }
    const double merit = evaluation_->error_ratio();
    const double step_inequality_limit = InequalityLimit(*evaluation_);
    // Progress: the largest error ratio falls, or that of a level between
    // the top and the lowest blocking one while it is above its tolerance
    // (its correction goes on under a conflict below it, which holds the
    // largest ratio), or the top's while it is beyond its band
    // (kPriorityBand: more than a step's drift, which under a conflict it
    // keeps correcting). The levels below may drift while the top corrects,
    // so the largest ratio's progress is then measured from where that
    // correction left it: an RCM catching up with a moving trocar under a
    // step cap (50 steps, the pose drifting from 6600 to 8900 tolerances)
    // had stalled 13 of 20 points of a breathing path (a helper's sweep).
    bool progress = merit < (1.0 - kStallProgress) * best_merit;
    if (progress) best_merit = merit;
    for (int k = 0; k + 1 < first_soft_level_; ++k) {
      const double ratio = evaluation_->level_error_ratio(k);
      if (ratio > (k == 0 ? kPriorityBand : 1.0) &&
          ratio < (1.0 - kStallProgress) * best_level_ratios_[k]) {
        best_level_ratios_[k] = ratio;
        if (k == 0) best_merit = merit;
        progress = true;
      }
    }
    if (progress) {
      steps_since_best = 0;
    } else if (++steps_since_best >= kStallWindow) {
      result.status = SolveStatus::kStalled;
      result.message = "the errors of the blocking tasks (pose, RCM, constraints) stopped falling";
      break;
    }
    // The top's second-order drift is let through (below) while the levels
    // below that the last step moved fall from step to step; once they stop,
    // never again this phase. A level whose share the guard cut whole need
    // not fall (with it, [[rcm], [axis], [pose]] under nsp lost the rule at
    // the pose's stagnation and kept the axis 0.6 rad off; a helper's sweep).
    if (levels_in_step > 1) {
      double below = 0.0, before = 0.0;  // largest error ratios of those levels, now and then
      for (int k = 1; k < levels_in_step; ++k) {
        below = std::max(below, evaluation_->level_error_ratio(k));
        before = std::max(before, level_ratios_[k]);
      }
      if (below > (1.0 - kStallProgress) * before) drift_allowed = false;
    }
    // The guard's bands, for the share of a level below: the top level's
    // error ratio may not grow beyond max(its value, kPriorityBand); a
    // level between must fall (by kStallProgress) until it is in that band.
    for (std::size_t k = 0; k < level_limits_.size(); ++k) {
      level_ratios_[k] = evaluation_->level_error_ratio(static_cast<int>(k));
      level_limits_[k] = std::max(
          k == 0 ? level_ratios_[k] : (1.0 - kStallProgress) * level_ratios_[k], kPriorityBand);
    }
    // A step that cuts the largest error ratio to kNewtonProgress of it is
    // converging: its excursions of the levels' errors (under that ratio) are transient.
    const double progress_limit = kNewtonProgress * merit;
    if (trial_evaluated) {
      evaluation_->Evaluate(result.q, X_BEd, /*with_tasks=*/true, /*with_objectives=*/false);
    }
    bool has_top = false;
    double alpha = 1.0;
    const StepStatus step_status = ComputeStep(result, guard_top, has_top, alpha, /*cuts=*/true);
    if (step_status != StepStatus::kOk) {
      result.status = step_status == StepStatus::kInfeasible ? SolveStatus::kInfeasible
                                                             : SolveStatus::kNumericalError;
      result.message = step_status == StepStatus::kInfeasible ? "the step problem is infeasible"
                                                              : "the step failed numerically";
      return false;
    }
    bool clamped = TrialPoint(result.q, alpha, has_top);
    if (has_top) {
      // Cut the rest back until the levels above the lowest share still in
      // it stay within their bands or the step converges; at worst only the
      // top level's step is taken. The cut shares go first, from the bottom
      // up (a soft one is kept only in a step that converges, so that it
      // never holds back the tasks that block convergence), then the rest
      // is halved, guarding the top level.
      int cutting = 0;  // the cut share being halved; num_cuts_: the rest
      // The top level's error ratio at the rest's last trial (twice this alpha).
      double previous_top = std::numeric_limits<double>::infinity();
      for (;;) {
        evaluation_->Evaluate(q_trial_, X_BEd, /*with_tasks=*/false);
        const bool converging = evaluation_->error_ratio() <= progress_limit;
        // The levels above the lowest share in the step stay within their
        // bands (a soft share: the levels between the top and the lowest
        // blocking one); then the step is taken if it converges or, for the
        // rest, if the top level stays within its band, or, for a blocking
        // level k's share, if the levels between converge as if alone, or
        // are near their tolerances while level k's error falls (else its
        // step only drags the levels above, a conflict: the share is cut).
        bool guarded = false;
        if (cutting == num_cuts_) {
          // Or the top's excess fell by kSecondOrderShrink when the rest was
          // halved: second order in the step, the drift that the top level's
          // next step corrects (quadratically), not a conflict's pull; under
          // a tight tolerance the band alone cut every step to nothing.
          // Only while the levels below make progress from step to step
          // (drift_allowed): under a conflict they stop, and the drift
          // would drag the top along.
          const double top = evaluation_->level_error_ratio(0);
          guarded = converging || LevelsWithinBands(1) ||
                    (drift_allowed && alpha > 0.0 && kSecondOrderShrink * top <= previous_top);
          previous_top = top;
        } else if (const int lowest = cut_levels_[cutting]; lowest >= first_soft_level_) {
          guarded = converging && LevelsWithinBands(lowest - 1, /*from=*/1);
        } else {
          guarded = LevelsWithinBands(lowest) &&
                    (converging || LevelsConvergeAlone(lowest) ||
                     (evaluation_->level_error_ratio(lowest) < level_ratios_[lowest] &&
                      LevelsNear(lowest)));
        }
        if (evaluation_->rcm_valid() && guarded) break;
        if (cutting < num_cuts_ && alpha > 0.0) {
          const double kept = 0.5 * (1.0 - cut_[cutting]);
          if (kept < kMinStepFraction) {
            cut_[cutting++] = 1.0;
          } else {
            cut_[cutting] = 1.0 - kept;
          }
          alpha = MaxRestFraction();
        } else if (alpha == 0.0) {
          break;
        } else {
          alpha = alpha * 0.5 < kMinStepFraction ? 0.0 : alpha * 0.5;
        }
        clamped = TrialPoint(result.q, alpha, true);
      }
    }
    // The levels whose shares this step kept: all but those of a share cut whole.
    levels_in_step = problem_->stack().num_levels();
    for (int c = 0; c < num_cuts_; ++c) {
      if (cut_[c] >= 1.0) levels_in_step = std::min(levels_in_step, cut_levels_[c]);
    }
    q_step_start_ = result.q;
    backtracks = 0;
    inequality_limit = step_inequality_limit;
    result.q = q_trial_;
    result.limit_clamps += clamped ? 1 : 0;
    trial_evaluated = has_top;
  }
  if (guard_top) {
    HoldTopLevel(X_BEd, result);
    // The hold's steps may end within every tolerance: then the correction
    // converged (nsp under a loose pose tolerance had said `stalled` at
    // points of pose error 0.18 < 0.3, its RCM held to 1e-9; a helper's sweep).
    evaluation_->Evaluate(result.q, X_BEd, /*with_tasks=*/false);
    if (evaluation_->Converged()) {
      result.status = SolveStatus::kConverged;
      result.message = "";
    }
  }
  return false;
}

void IkSolver::HoldUpperLevels(const Pose& X_BEd, SolveResult& result) {
  const int upper = first_soft_level_ - 2;  // levels 0..upper: the blocking ones but the lowest
  if (upper < 1) return;
  const auto worst_ratio = [&] {
    double worst = 0.0;
    for (int j = 0; j <= upper; ++j) worst = std::max(worst, evaluation_->level_error_ratio(j));
    return worst;
  };
  for (int k = 0; k < kHoldSteps; ++k) {
    evaluation_->Evaluate(result.q, X_BEd, /*with_tasks=*/true, /*with_objectives=*/false);
    if (evaluation_->has_rcm() && !evaluation_->rcm_valid()) return;
    const double before = worst_ratio();
    if (before < 0.5) return;
    const double inequality_limit = InequalityLimit(*evaluation_);
    // The level with the largest ratio is the one these steps correct; the
    // levels above it stay within their bands (max(ratio, kPriorityBand)):
    // a step that only lowered the largest ratio had traded a met position
    // level for the axis level below it (up to 6 cm, nsp on [[rcm], [position],
    // [axis], [pose]]; a helper's sweep).
    int worst_level = 0;
    for (int j = 0; j <= upper; ++j) {
      level_ratios_[j] = evaluation_->level_error_ratio(j);
      if (level_ratios_[j] > level_ratios_[worst_level]) worst_level = j;
    }
    const StepStatus status = DoStep(qdot_);
    ++result.iterations;
    if (status != StepStatus::kOk || !LevelStep(upper, level_step_) || !level_step_.allFinite()) {
      return;
    }
    CappedStep(level_step_);
    q_trial_ = result.q + step_;
    const bool clamped = ClampTrial();
    evaluation_->Evaluate(q_trial_, X_BEd, /*with_tasks=*/false);
    // Only while these levels agree: a step that does not lower their
    // largest error ratio, or drags a level above the one it corrects, is not taken.
    // Nor one that violates an inequality further than its tolerance and its
    // value (the step's linearisation holds to first order only: hqp had
    // ended a stalled point 0.19 mm across a plane on a wrist segment, a
    // helper's sweep).
    if (!evaluation_->rcm_valid() || !(worst_ratio() < before) ||
        evaluation_->inequality_error_ratio() > inequality_limit) {
      return;
    }
    for (int j = 0; j < worst_level; ++j) {
      if (evaluation_->level_error_ratio(j) > std::max(level_ratios_[j], kPriorityBand)) return;
    }
    result.q = q_trial_;
    result.limit_clamps += clamped ? 1 : 0;
  }
}

void IkSolver::HoldTopLevel(const Pose& X_BEd, SolveResult& result) {
  HoldUpperLevels(X_BEd, result);
  for (int k = 0; k < kHoldSteps; ++k) {
    evaluation_->Evaluate(result.q, X_BEd, /*with_tasks=*/true, /*with_objectives=*/false);
    if ((evaluation_->has_rcm() && !evaluation_->rcm_valid()) ||
        evaluation_->top_level_error_ratio() < 0.5) {
      return;
    }
    bool has_top = false;
    double max_alpha = 0.0;
    if (ComputeStep(result, /*split=*/true, has_top, max_alpha) != StepStatus::kOk || !has_top) {
      return;
    }
    const bool clamped = TrialPoint(result.q, 0.0, /*with_top=*/true);
    evaluation_->Evaluate(q_trial_, X_BEd, /*with_tasks=*/false);
    // Not a step that closes the shaft. The top level's step is taken where
    // it presses an inequality (unlike HoldUpperLevels'): refusing it had
    // left the RCM 5.6 mm off on a 12-joint snake, where taking it crosses a
    // plane by 0.36 tolerances (a helper's sweep).
    if (evaluation_->has_rcm() && !evaluation_->rcm_valid()) return;
    result.limit_clamps += clamped ? 1 : 0;
    result.q = q_trial_;
  }
}

double IkSolver::NextStepFraction(double alpha, bool valid, double gain, double slope,
                                  double band_ratio) {
  double next = 0.5 * alpha;
  if (valid) {
    // m along the step as the parabola m0 + slope a + c a^2 through the trial.
    const double c = (gain - slope * alpha) / (alpha * alpha);
    if (gain <= 0.0 && c < 0.0) next = std::min(next, -slope / (2.0 * c));
    // The task errors the step leaves grow as a^2 (its second-order drift).
    if (band_ratio > 1.0) next = std::min(next, alpha / std::sqrt(band_ratio));
  }
  return std::max(next, kMinShrink * alpha);
}

void IkSolver::SaveOptimisationState(double objective_scale, SolveResult& result) const {
  result.optimisation.objective_scale = objective_scale;
  if (uses_curvature_) {
    result.optimisation.curvature = curvature_;
  } else {
    result.optimisation.curvature.Clear();
  }
}

void IkSolver::UpdateCurvature(const VectorX& q) {
  objective_gradient_.setZero();
  const Stack& stack = problem_->stack();
  for (int k = 0; k < stack.num_levels(); ++k) {
    for (int i = 0; i < static_cast<int>(stack.levels[k].size()); ++i) {
      const StackTask& t = stack.levels[k][i];
      if (t.task->kind() != TaskKind::kObjective) continue;
      const IkEvaluation::TaskRows& rows = evaluation_->level_rows(k, i);
      if (!rows.valid) return;
      for (Eigen::Index r = 0; r < rows.jacobian.rows(); ++r) {
        objective_gradient_.noalias() += t.weight * rows.jacobian.row(r).transpose();
      }
    }
  }
  if (objective_gradient_.allFinite()) curvature_.Update(q, objective_gradient_);
}

void IkSolver::Optimise(const Pose& X_BEd, SolveResult& result) {
  const SolverSettings& s = settings();
  optimising_ = true;
  objective_scale_ = initial_objective_scale_;
  // The model is carried along the path; its pairs are not (the target moved).
  curvature_.ForgetLastPoint();
  for (int k = 0; k < s.manipulability_steps && BudgetLeft(result, 0.5); ++k) {
    evaluation_->Evaluate(result.q, X_BEd);
    if (uses_curvature_) UpdateCurvature(result.q);
    const double m_before = evaluation_->manipulability();
    const double limit = std::max(evaluation_->error_ratio(), kOptimisationBand);
    // The band is for the tasks: a hard inequality (a distance constraint)
    // may not be violated further than it is, or than its tolerance.
    const double inequality_limit = InequalityLimit(*evaluation_);
    bool has_top = false;
    double max_alpha = 1.0;
    if (ComputeStep(result, /*split=*/false, has_top, max_alpha) != StepStatus::kOk) break;
    // A step along which m falls to first order (its correction of the
    // other tasks outweighs the optimisation) cannot raise it: phase 2 ends.
    const double slope = evaluation_->manipulability_gradient().dot(step_);
    if (!(slope > 0.0)) break;
    // Each step is tried whole, then scaled back; the trust region is on the
    // objective's target (objective_scale_): twice the part of it the last
    // step took. So the step's correction of the other tasks is taken whole.
    double alpha = 1.0;
    bool accepted = false;
    bool clamped = false;
    for (;;) {
      clamped = TrialPoint(result.q, alpha);
      evaluation_->Evaluate(q_trial_, X_BEd, /*with_tasks=*/false);
      const bool valid = !evaluation_->has_rcm() || evaluation_->rcm_valid();
      const double m = evaluation_->manipulability();
      const double ratio = evaluation_->error_ratio();
      if (valid && ratio <= limit && evaluation_->inequality_error_ratio() <= inequality_limit &&
          m > m_before) {
        accepted = true;
        break;
      }
      alpha = NextStepFraction(alpha, valid, m - m_before, slope, ratio / limit);
      if (alpha < kMinStepFraction) break;
    }
    if (!accepted) break;
    result.q = q_trial_;
    result.limit_clamps += clamped ? 1 : 0;
    objective_scale_ = std::min(1.0, 2.0 * alpha * objective_scale_);
    if (std::log(evaluation_->manipulability() / m_before) < kMinLogManipulabilityGain) break;
  }
  SaveOptimisationState(objective_scale_, result);
  optimising_ = false;
  objective_scale_ = 1.0;
}

bool IkSolver::LimitEscapeSeed(const Model& model, const VectorX& seed, const VectorX& q_stalled,
                               VectorX& escape) {
  escape = seed;
  bool moved = false;
  for (int j = 0; j < model.num_joints(); ++j) {
    const double lower = model.lower_limits()[j], upper = model.upper_limits()[j];
    const double range = upper - lower;
    if (!std::isfinite(range) || !(range > 0.0)) continue;
    double& value = escape[j];
    if (q_stalled[j] >= upper - kHeldLimitFraction * range) {
      value = std::min(value, upper - kLimitEscapeFraction * range);
    } else if (q_stalled[j] <= lower + kHeldLimitFraction * range) {
      value = std::max(value, lower + kLimitEscapeFraction * range);
    }
    moved = moved || value != seed[j];
  }
  return moved;
}

void IkSolver::DoSolve(const Pose& X_BEd, SolveResult& result) {
  const SolverSettings& s = settings();
  const bool optimise = s.manipulability && s.manipulability_steps > 0 && s.gains.K_t3 > 0.0;
  const double handover = optimise ? kHandoverBand : 0.0;
  q_seed_ = result.q;
  // With the optimisation, phase 1 hands over once the errors are within
  // kHandoverBand: phase 2's steps go on correcting them as they optimise.
  bool handed_over = Correct(X_BEd, result, handover);
  // The corner escape (header): phase 1 once more from the seed moved off
  // the limits it stalled at; if that does not converge, the first attempt stands.
  bool escaped = false;
  const char* first_message = result.message;
  const auto first_attempt_stands = [&] {
    result.q = q_first_;
    result.status = SolveStatus::kStalled;
    result.message = first_message;
  };
  if (!handed_over && result.status == SolveStatus::kStalled &&
      LimitEscapeSeed(problem_->model(), q_seed_, result.q, q_escape_)) {
    q_first_ = result.q;
    result.q = q_escape_;
    result.message = "";
    OnSolveStart();
    handed_over = Correct(X_BEd, result, handover);
    escaped = true;
    if (!handed_over && result.status != SolveStatus::kConverged) {
      first_attempt_stands();
      return;
    }
  }
  if (!handed_over && (result.status != SolveStatus::kConverged || !optimise)) {
    if (escaped) result.message = kEscapeMessage;
    return;
  }
  q_converged_ = result.q;
  Optimise(X_BEd, result);
  Correct(X_BEd, result);
  if (result.status == SolveStatus::kConverged) {
    if (escaped) result.message = kEscapeMessage;
    return;
  }
  // The optimisation may never cost the point its convergence: back to
  // phase 1's end, corrected on if it was handed over before converging.
  result.q = q_converged_;
  if (handed_over) {
    Correct(X_BEd, result);
    if (result.status != SolveStatus::kConverged) {
      if (escaped) first_attempt_stands();
      return;
    }
  }
  result.status = SolveStatus::kConverged;
  result.message =
      "the optimised configuration did not converge again; returned the "
      "converged one from before the optimisation";
}

void IkSolver::RequireSetup(const char* call) const {
  if (problem_ == nullptr) {
    throw InputError(std::string(name()) + ": " + call + " before Setup (no chain to solve for)");
  }
}

void IkSolver::SetTrocar(const Vector3& p_trocar_B) {
  RequireSetup("SetTrocar");
  if (!p_trocar_B.allFinite()) {
    throw InputError(std::string(name()) + ": SetTrocar: the trocar is not finite");
  }
  evaluation_->SetTrocar(p_trocar_B);
  OnTrocar(p_trocar_B);
}

StepStatus IkSolver::Step(const Pose& X_BEd, const Eigen::Ref<const VectorX>& q,
                          Eigen::Ref<VectorX> qdot) {
  RequireSetup("Step");
  const int n = problem_->model().num_joints();
  if (q.size() != n || qdot.size() != n) {
    throw InputError(std::string(name()) + ": Step: q and qdot need " + std::to_string(n) +
                     " values (one per joint), got " + std::to_string(q.size()) + " and " +
                     std::to_string(qdot.size()));
  }
  // As Solve: a target that is not a rigid transform gets no step (a
  // helper's sweep: a rotation scaled by 3 had qdot of norm 2.5).
  if (!IsRigid(X_BEd)) {
    qdot.setZero();
    return StepStatus::kNumericalError;
  }
  optimising_ = settings().manipulability;
  evaluation_->Evaluate(q, X_BEd, /*with_tasks=*/true, /*with_objectives=*/optimising_);
  return DoStep(qdot);
}

}  // namespace rcmik
