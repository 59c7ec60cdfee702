#include "rcmik/solvers/nlp/ceres_solver.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "rcmik/tasks/manipulability_task.h"
#include "rcmik/tasks/rcm_task.h"

namespace rcmik {
namespace {
constexpr double kMinManipulabilityTarget = 0.1;
// Relative gain of m per successful iteration below which the manipulability
// pull has stalled (StopWhenReached).
constexpr double kManipulabilityStall = 1e-5;

// Ends the solve at the first successful iteration at which
//  - the pose and RCM meet the scenario's tolerances and, with manipulability
//    on, m(q) gained less than kManipulabilityStall (relative) in the
//    iteration (`limit_hit` false). The manipulability residual pulls toward
//    m_ref = K_r3 m(seed), above any reachable m, so without this LM creeps
//    along the self-motion until max_num_iterations (measured on
//    kc1_lissajous: 1000 iterations, ~20 ms per point; docs/nlp_solvers.md);
//  - or a joint not yet held sits at a limit with the cost's descent pointing
//    out of it (`limit_hit` true; CeresSolver::PushesOutOfLimits). Ceres clamps each
//    step to the bounds, so from there LM stalls with ever smaller steps
//    (measured on iiwa_insertion_helix_rcm, manipulability on: 55-80
//    iterations per point ending at the parameter tolerance with the pose
//    and RCM errors 1e-4-1e-2). The solver then holds the joint and solves
//    again.
template <typename PushesOut>
class StopWhenReached final : public ceres::IterationCallback {
 public:
  StopWhenReached(IkEvaluation& problem, const Pose& X_BEd, const VectorX& q, bool manipulability,
                  const PushesOut& pushes_out)
      : problem_(problem),
        X_BEd_(X_BEd),
        q_(q),
        manipulability_(manipulability),
        pushes_out_(pushes_out) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration > 0 && !summary.step_is_successful) return ceres::SOLVER_CONTINUE;
    if (summary.iteration > 0 && pushes_out_()) {
      limit_hit = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    problem_.Evaluate(q_, X_BEd_, /*with_tasks=*/false);
    const double m = problem_.manipulability();
    const bool stalled = !manipulability_ || m - m_last_ <= kManipulabilityStall * m_last_;
    m_last_ = m;
    return summary.iteration > 0 && stalled && problem_.Converged()
               ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
               : ceres::SOLVER_CONTINUE;
  }

  bool limit_hit = false;

 private:
  IkEvaluation& problem_;
  const Pose& X_BEd_;
  const VectorX& q_;  // the parameter block, current with update_state_every_iteration
  bool manipulability_;
  const PushesOut& pushes_out_;
  double m_last_ = 0.0;
};
}  // namespace

// The residual of the stack (ceres_solver.h): one block of rows per task of
// the levels (the constraints, which CheckStack limits to joint_limits, are
// the parameter bounds), then the damping rows.
class CeresSolver::Residual final : public ceres::CostFunction {
 public:
  explicit Residual(IkEvaluation& problem) : problem_(problem) {
    n_ = problem.num_joints();
    const Stack& stack = problem.stack();
    int rows = 0;
    // The levels from the lowest up, and in each the equalities before the
    // objectives: on the paper's stack the rows of before the stack (pose,
    // RCM, log m), which keeps its results to the bit (the order is
    // immaterial to the least squares otherwise).
    std::vector<std::pair<int, int>> order;
    for (int pass = 0; pass < 2; ++pass) {
      for (int k = stack.num_levels() - 1; k >= 0; --k) {
        for (std::size_t i = 0; i < stack.levels[k].size(); ++i) {
          const bool objective = stack.levels[k][i].task->kind() == TaskKind::kObjective;
          if (objective == (pass == 1)) order.emplace_back(k, static_cast<int>(i));
        }
      }
    }
    for (const auto& [k, i] : order) {
      const StackTask& t = stack.levels[k][i];
      Term term;
      term.level = k;
      term.index = i;
      term.sqrt_weight = std::sqrt(t.weight);
      term.gain = t.gain;
      switch (t.task->kind()) {
        case TaskKind::kEquality:
          // The RCM as its full 3-row residual (restoration.h).
          term.use = t.task->type() == "rcm" ? Use::kRcm : Use::kEquality;
          term.rows = term.use == Use::kRcm ? 3 : t.task->rows();
          break;
        case TaskKind::kObjective:
          // Not with the optimisation off (solver.manipulability false), as
          // in the differential solvers.
          if (!problem.settings().manipulability) continue;
          term.use = Use::kObjective;
          term.rows = 1;
          term.manipulability = dynamic_cast<const ManipulabilityTask*>(t.task.get()) != nullptr;
          has_objective_ = true;
          break;
        case TaskKind::kInequality:  // joint_limits (CheckStack): the bounds
          continue;
      }
      term.row = rows;
      rows += term.rows;
      terms_.push_back(term);
    }
    sqrt_d_ = std::sqrt(problem.settings().gains.K_d2);
    set_num_residuals(rows + n_);
    mutable_parameter_block_sizes()->push_back(n_);
    seed_.setZero(n_);
  }

  bool has_objective() const { return has_objective_; }

  // Target of each objective from the problem as evaluated at the seed:
  // c_ref = log(max(gain m(seed), kMinManipulabilityTarget)) for c = log m.
  // optimise false: the objective rows are written as 0 (the correction
  // solve); the residual keeps its size so that the problem is unchanged.
  void Reset(const Pose& X_BEd, const VectorX& seed, bool optimise) {
    X_BEd_ = X_BEd;
    seed_ = seed;
    optimise_ = optimise;
  }
  void SetTargetsFromSeed() {
    for (Term& t : terms_) {
      if (t.use != Use::kObjective) continue;
      const IkEvaluation::TaskRows& rows = problem_.level_rows(t.level, t.index);
      // The paper's m(seed) as before the stack (the problem's, kFull).
      const double m = t.manipulability ? problem_.manipulability() : std::exp(rows.value[0]);
      t.log_ref = std::log(std::max(t.gain * m, kMinManipulabilityTarget));
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const VectorX> q(parameters[0], n_);
    if (!q.allFinite()) return false;
    problem_.Evaluate(q, X_BEd_, /*with_tasks=*/jacobians != nullptr || has_objective_);
    if (problem_.has_rcm() && !problem_.rcm_valid()) return false;
    const int rows = num_residuals();
    Eigen::Map<VectorX> r(residuals, rows);
    using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const bool with_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    // Row-major rows x n: d r_i / d q_j.
    Eigen::Map<RowMajorMatrix> J(with_jacobian ? jacobians[0] : nullptr, with_jacobian ? rows : 0,
                                 n_);
    for (const Term& t : terms_) {
      const IkEvaluation::TaskRows& task = problem_.level_rows(t.level, t.index);
      if (!task.valid) return false;
      switch (t.use) {
        case Use::kRcm: {
          const RcmState& state = RcmTask::State(*task.workspace);
          r.segment<3>(t.row) = t.sqrt_weight * state.residual_B;
          // d(p_t - p_rcm)/dq = -J_rcm
          if (with_jacobian) J.middleRows<3>(t.row) = -t.sqrt_weight * state.J_rcm;
          break;
        }
        case Use::kEquality:
          r.segment(t.row, t.rows) = t.sqrt_weight * task.value;
          if (with_jacobian) J.middleRows(t.row, t.rows) = t.sqrt_weight * task.jacobian;
          break;
        case Use::kObjective:
          r[t.row] = optimise_ ? t.sqrt_weight * (t.log_ref - task.value[0]) : 0.0;
          if (with_jacobian) {
            if (optimise_ && t.manipulability) {
              // grad log m = grad m / m, written as before the stack.
              const double m =
                  std::max(problem_.manipulability(), ManipulabilityTask::kMinManipulability);
              J.row(t.row) = (-t.sqrt_weight / m) * problem_.manipulability_gradient().transpose();
            } else if (optimise_) {
              J.row(t.row) = -t.sqrt_weight * task.jacobian.row(0);
            } else {
              J.row(t.row).setZero();
            }
          }
          break;
      }
    }
    r.tail(n_) = sqrt_d_ * (q - seed_);
    if (with_jacobian) {
      J.bottomRows(n_).setZero();
      J.bottomRows(n_).diagonal().setConstant(sqrt_d_);
      if (!J.allFinite()) return false;
    }
    return r.allFinite();
  }

 private:
  enum class Use { kRcm, kEquality, kObjective };
  struct Term {
    int level = 0, index = 0;  // in the stack's levels
    Use use = Use::kEquality;
    int row = 0, rows = 0;
    double sqrt_weight = 1.0, gain = 1.0;
    bool manipulability = false;  // the paper's "manipulability" task (6 x n m)
    double log_ref = 0.0;         // objectives: c_ref
  };

  IkEvaluation& problem_;
  std::vector<Term> terms_;
  int n_ = 0;
  double sqrt_d_ = 0.0;
  bool has_objective_ = false;
  bool optimise_ = true;
  Pose X_BEd_ = Pose::Identity();
  VectorX seed_;
};

std::string CeresSolver::CheckStack(const Stack& stack) const {
  if (std::string base = NlpSolverBase::CheckStack(stack); !base.empty()) return base;
  auto refuse = [](const std::string& where, const StackTask& t) {
    return where + " '" + std::string(t.task->type()) +
           "' is an inequality: ceres solves bounded least squares and takes no inequalities "
           "but the joint limits (its parameter bounds); use ipopt or nlopt, or hqp";
  };
  for (std::size_t k = 0; k < stack.levels.size(); ++k) {
    for (std::size_t i = 0; i < stack.levels[k].size(); ++i) {
      const StackTask& t = stack.levels[k][i];
      if (t.task->kind() == TaskKind::kInequality && t.task->type() != "joint_limits") {
        return refuse("tasks[" + std::to_string(k) + "][" + std::to_string(i) + "]", t);
      }
    }
  }
  for (std::size_t j = 0; j < stack.constraints.size(); ++j) {
    if (stack.constraints[j].task->type() != "joint_limits") {
      return refuse("constraints[" + std::to_string(j) + "]", stack.constraints[j]);
    }
  }
  return {};
}

CeresSolver::CeresSolver() = default;
CeresSolver::~CeresSolver() = default;

// Ceres reports through glog whatever logging_type says (its minimizer's
// LOG(ERROR) when an evaluation fails: 200 lines on stderr for one `rcmik ik`
// run with a prismatic range of 1e200, a helper's sweep); here a solve's
// outcome is its status. A host that has set glog up keeps its settings.
namespace {
void QuietCeresLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) FLAGS_minloglevel = google::GLOG_FATAL;
  });
}
}  // namespace

void CeresSolver::SetupBackend() {
  QuietCeresLogging();
  const int n = problem().num_joints();
  q_.setZero(n);
  residual_ = std::make_unique<Residual>(mutable_evaluation());
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // held_manifold_
  ceres_problem_ = std::make_unique<ceres::Problem>(options);
  ceres_problem_->AddResidualBlock(residual_.get(), nullptr, q_.data());
  const Model& model = problem().model();
  fixed_ = model.lower_limits().array() == model.upper_limits().array();
  for (int i = 0; i < n; ++i) {
    if (fixed_[i]) continue;
    ceres_problem_->SetParameterLowerBound(q_.data(), i, model.lower_limits()[i]);
    ceres_problem_->SetParameterUpperBound(q_.data(), i, model.upper_limits()[i]);
  }
  const int rows = residual_->num_residuals();
  r_buf_.setZero(rows);
  J_buf_.setZero(rows, n);
  g_buf_.setZero(n);
  held_ = fixed_;
  held_indices_.reserve(n);
  held_manifold_.reset();
  if (held_.any()) ApplyHeld();
}

void CeresSolver::BeginPoint(const Pose& X_BEd) {
  solve_start_ = std::chrono::steady_clock::now();
  mutable_evaluation().Evaluate(seed(), X_BEd, /*with_tasks=*/false);
  residual_->SetTargetsFromSeed();
}

bool CeresSolver::FarFromFeasible(const Pose&) {
  // The problem as BeginPoint evaluated it at the seed.
  return restoration().Violation() > Restoration::kFarStart;
}

CeresSolver::Outcome CeresSolver::Minimise(const Pose& X_BEd, bool optimise, SolveResult& result) {
  IkEvaluation& p = mutable_evaluation();
  q_ = result.q;
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  // What is left of the backend's budget (the point's max_iterations, as
  // for the other backends: a cap of 1000 of its own ended points
  // `max_iterations` with the point's budget far from spent).
  const int iterations_left = backend_iterations() - result.iterations;
  if (iterations_left <= 0) return Outcome::kIterationBudget;
  options.max_num_iterations = iterations_left;
  // What is left of the point's budget (DoSolve's clock).
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start_).count();
  options.max_solver_time_in_seconds = std::max(1e-6, 1e-3 * settings().max_time_ms - elapsed_s);
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-12;
  const auto pushes_out = [this] { return PushesOutOfLimits(/*hold=*/false); };
  StopWhenReached<decltype(pushes_out)> stop(p, X_BEd, q_, optimise, pushes_out);
  options.update_state_every_iteration = true;
  options.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(options, ceres_problem_.get(), &summary);
  // summary.iterations[0] is the start (Ceres' iteration 0), not a step.
  const int steps = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  result.iterations += steps;
  if (q_.allFinite()) result.q = q_;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return stop.limit_hit ? Outcome::kAtLimit : Outcome::kSettled;
    case ceres::NO_CONVERGENCE:
      return TimeBudgetExceeded() || steps < options.max_num_iterations ? Outcome::kTimeBudget
                                                                        : Outcome::kIterationBudget;
    default:
      return Outcome::kFailed;
  }
}

bool CeresSolver::PushesOutOfLimits(bool hold) {
  const Model& model = problem().model();
  const VectorX& lower = model.lower_limits();
  const VectorX& upper = model.upper_limits();
  const int n = static_cast<int>(q_.size());
  bool any_at_limit = false;
  for (int i = 0; i < n && !any_at_limit; ++i) {
    any_at_limit = !held_[i] && (q_[i] <= lower[i] || q_[i] >= upper[i]);
  }
  if (!any_at_limit || held_.count() + 1 >= n) return false;
  // Gradient of the cost (1/2)|r|^2 at q_: J^T r.
  const double* parameters[] = {q_.data()};
  double* jacobians[] = {J_buf_.data()};
  if (!residual_->Evaluate(parameters, r_buf_.data(), jacobians)) return false;
  g_buf_.noalias() = J_buf_.transpose() * r_buf_;
  bool found = false;
  for (int i = 0; i < n && held_.count() + 1 < n; ++i) {
    if (held_[i]) continue;
    // The descent direction -g leaves the box at this limit.
    if ((q_[i] <= lower[i] && g_buf_[i] > 0.0) || (q_[i] >= upper[i] && g_buf_[i] < 0.0)) {
      found = true;
      if (!hold) break;
      held_[i] = true;
    }
  }
  if (hold && found) ApplyHeld();
  return found;
}

void CeresSolver::ApplyHeld() {
  held_indices_.clear();
  for (Eigen::Index i = 0; i < held_.size(); ++i) {
    if (held_[i]) held_indices_.push_back(static_cast<int>(i));
  }
  std::unique_ptr<ceres::Manifold> manifold;
  if (!held_indices_.empty()) {
    manifold =
        std::make_unique<ceres::SubsetManifold>(static_cast<int>(held_.size()), held_indices_);
  }
  ceres_problem_->SetManifold(q_.data(), manifold.get());  // nullptr: none
  held_manifold_ = std::move(manifold);                    // the Problem does not own it
}

void CeresSolver::ReleaseHeld() {
  if ((held_ != fixed_).any()) {
    held_ = fixed_;
    ApplyHeld();
  }
}

CeresSolver::Outcome CeresSolver::MinimiseWithinLimits(const Pose& X_BEd, bool optimise,
                                                       SolveResult& result) {
  q_ = result.q;
  PushesOutOfLimits(/*hold=*/true);
  for (;;) {
    const Outcome outcome = Minimise(X_BEd, optimise, result);
    if (outcome == Outcome::kSettled) {
      IkEvaluation& p = mutable_evaluation();
      p.Evaluate(result.q, X_BEd, /*with_tasks=*/false);
      if (p.Converged()) return outcome;
      // Settled short of the tolerances: stalled at a limit (a joint that
      // reached it in the last step, after the callback's check)?
    } else if (outcome != Outcome::kAtLimit) {
      return outcome;
    }
    q_ = result.q;
    // Holds every free joint that pushes out of its limit and solves again;
    // the held set grows, so this ends after at most n - 1 restarts.
    if (!PushesOutOfLimits(/*hold=*/true)) return Outcome::kSettled;
  }
}

void CeresSolver::RunBackend(const Pose& X_BEd, SolveResult& result) {
  IkEvaluation& p = mutable_evaluation();
  result.message = "";
  result.iterations = 0;
  p.Evaluate(result.q, X_BEd, /*with_tasks=*/false);
  if (p.has_rcm() && !p.rcm_valid()) {
    result.status = SolveStatus::kNumericalError;
    result.message = "the shaft frames coincide: the RCM is undefined";
    return;
  }
  const bool optimise = residual_->has_objective();
  residual_->Reset(X_BEd, seed(), optimise);
  ReleaseHeld();
  Outcome outcome = MinimiseWithinLimits(X_BEd, optimise, result);
  p.Evaluate(result.q, X_BEd, /*with_tasks=*/false);
  bool reached = p.Converged();
  if (outcome == Outcome::kSettled && !reached) {
    // Correction: the minimum is a compromise of the equality rows with the
    // objectives' pull (residuals ~ K_t3 log(m_ref / m) |grad log m| /
    // sigma^2; on a chain whose m keeps rising into a joint limit that can
    // exceed the tolerances) and with the damping toward the seed (~ K_d2
    // |q - seed| / sigma^2, above a tolerance of 1e-10 from seeds 0.3 rad
    // off: CeresToleranceTest). Solve the equality rows alone from there,
    // damped toward that point, as the differential solvers' phase 3.
    residual_->Reset(X_BEd, result.q, /*optimise=*/false);
    outcome = MinimiseWithinLimits(X_BEd, /*optimise=*/false, result);
    p.Evaluate(result.q, X_BEd, /*with_tasks=*/false);
    reached = p.Converged();
  }
  switch (outcome) {
    case Outcome::kSettled:
    case Outcome::kAtLimit:  // not returned by MinimiseWithinLimits
      if (reached) {
        result.status = SolveStatus::kConverged;
      } else {
        result.status = SolveStatus::kInfeasible;
        result.message =
            "the least-squares minimum from this start does not reach the target (a local "
            "minimum: the target is unreachable, or reachable only from another start)";
      }
      return;
    // A budget stop is never a convergence, even where the point meets the
    // tolerances (the manipulability pull had not settled; DoSolve may fall
    // back).
    case Outcome::kTimeBudget:
      result.status = SolveStatus::kTimeBudget;
      return;
    case Outcome::kIterationBudget:
      result.status = SolveStatus::kMaxIterations;
      return;
    case Outcome::kFailed:
      result.status = SolveStatus::kNumericalError;
      result.message = "Ceres failed (the residuals could not be evaluated)";
      return;
  }
}

}  // namespace rcmik
