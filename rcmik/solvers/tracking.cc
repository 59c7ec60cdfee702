#include "rcmik/solvers/tracking.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/number.h"
#include "rcmik/problems/stack.h"
#include "rcmik/solvers/hqp/hierarchical_qp_solver.h"
#include "rcmik/solvers/restoration.h"
#include "rcmik/solvers/seed_predictor.h"
#include "rcmik/solvers/start_search.h"

namespace rcmik {

TimingSummary SummariseTimes(std::vector<double> t) {
  TimingSummary s;
  if (t.empty()) return s;
  std::sort(t.begin(), t.end());
  auto quantile = [&](double p) {  // linear interpolation between order statistics
    const double pos = p * static_cast<double>(t.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, t.size() - 1);
    return t[lo] + (pos - static_cast<double>(lo)) * (t[hi] - t[lo]);
  };
  double sum = 0.0;
  for (double v : t) sum += v;
  s.mean = sum / static_cast<double>(t.size());
  s.median = quantile(0.5);
  s.p95 = quantile(0.95);
  s.max = t.back();
  return s;
}

namespace {

// What a start's solve holds: the blocking equality tasks of the scenario's stack
// (nullopt: the paper's pose and RCM), so that a position or axis stack is
// not asked for the full pose (a helper's sweep: such scenarios failed
// `start: auto` and `first_point` on a pose error of 0.056); its
// inequalities are for HoldConstraints, below.
std::optional<Stack> StartStack(const ScenarioInstance& instance) {
  std::optional<Stack> stack = ScenarioStack(instance, StackLayout::kTwoLevel);
  if (!stack) return stack;
  stack->constraints.clear();
  for (std::vector<StackTask>& level : stack->levels) {
    level.erase(std::remove_if(level.begin(), level.end(),
                               [](const StackTask& t) {
                                 return t.task->kind() != TaskKind::kEquality ||
                                        !t.blocks_convergence();
                               }),
                level.end());
  }
  stack->levels.erase(
      std::remove_if(stack->levels.begin(), stack->levels.end(),
                     [](const std::vector<StackTask>& level) { return level.empty(); }),
      stack->levels.end());
  if (stack->levels.empty()) return std::nullopt;
  return stack;
}

// A start found without the scenario's inequalities (the restoration and the
// start search hold the equalities only) may lie on the wrong side of one:
// e.g. the first helix point of kc2_helix_tissue_plane is below the plane.
// Seeded from there, the unconverged points that follow (each seeded with the
// start) begin in violation. Such a start is moved back by the strict hqp on
// the scenario's stack (the inequalities hard at every level, the RCM above
// the pose), manipulability off, the iteration budget deciding; it then holds
// the constraints with the first pose as close as they allow.
VectorX HoldConstraints(const ScenarioInstance& instance, const VectorX& q, const char* mode) {
  const Scenario& scenario = instance.scenario;
  const std::optional<Stack> stack = ScenarioStack(instance, StackLayout::kTwoLevel);
  if (!stack || !stack->HasInequalities()) return q;
  SolverSettings settings = scenario.solver;
  settings.manipulability = false;
  settings.max_time_ms = kStartBudgetMs;
  const IkProblem definition(instance.model, instance.rcm, settings, *stack);
  IkEvaluation evaluation(definition);
  evaluation.Evaluate(q, instance.path.front(), /*with_tasks=*/false);
  if (evaluation.inequality_error_ratio() <= 1.0) return q;
  std::unique_ptr<IkSolver> hqp = HierarchicalQpSolver::TwoLevel();
  hqp->Setup(instance.model, instance.rcm, settings, stack);
  SolveResult result;
  hqp->Solve(instance.path.front(), q, result);
  evaluation.Evaluate(result.q, instance.path.front(), /*with_tasks=*/false);
  const bool rcm_held = !instance.rcm || result.rcm_error <= settings.rcm_error_max;
  if (evaluation.inequality_error_ratio() > 1.0 || !rcm_held) {
    std::ostringstream message;
    // Say which failed: a clearance within tolerance had been called a crossing.
    message << scenario.file << ": start: " << mode << ": the start configuration crosses a "
            << "constraint; moved back by hqp (" << ToString(result.status) << "), "
            << (evaluation.inequality_error_ratio() > 1.0 ? "it still crosses one"
                                                          : "it no longer holds the RCM")
            << " (clearance " << result.min_clearance << " m, RCM error " << result.rcm_error
            << " m)";
    throw InputError(message.str());
  }
  return result.q;
}

}  // namespace

VectorX StartConfiguration(const ScenarioInstance& instance) {
  const Scenario& scenario = instance.scenario;
  if (scenario.start == StartMode::kAuto) {
    if (instance.path.empty()) return NominalConfiguration(instance.model);
    // A start for the path, when the path is followed (not with `seeding:
    // common`, whose points are each solved from the start).
    StartSearchOptions options;
    if (scenario.seeding != SeedingMode::kCommon) {
      options.path.assign(instance.path.begin() + 1, instance.path.end());
      if (scenario.rcm && scenario.rcm->motion) {
        for (int i = 1; i < static_cast<int>(instance.path.size()); ++i) {
          options.trocars.push_back(scenario.rcm->TrocarAt(i));
        }
      }
    }
    const StartSearchResult search =
        SearchStart(instance.model, instance.rcm, scenario.solver, instance.path.front(), options,
                    StartStack(instance));
    if (search.found()) return HoldConstraints(instance, search.attempts[search.chosen].q, "auto");
    const StartAttempt& best = search.attempts[search.best];
    std::ostringstream message;
    message << scenario.file << ": start: auto: no start configuration found: the first path point"
            << (instance.rcm ? " with the shaft through the trocar" : "")
            << " was not reached from the joint-range midpoints nor from " << options.max_restarts
            << " seeded restarts (seed " << options.seed << "); closest attempt ("
            << (search.best == 0 ? std::string("the midpoints")
                                 : "restart " + std::to_string(search.best))
            << "): pose error " << best.pose_error << " (max_error " << scenario.solver.max_error
            << ")";
    if (instance.rcm) {
      message << ", RCM error " << best.rcm_error << " m (rcm_error_max "
              << scenario.solver.rcm_error_max << " m)";
    }
    if (search.clock_cut) {
      message << "; the search stopped at its " << options.max_time_s << " s clock after "
              << search.attempts.size() << " attempt(s)";
    }
    throw InputError(message.str());
  }
  if (scenario.q0.size() != instance.model.num_joints()) {  // InstantiateScenario checks this
    throw InputError(scenario.file + ": q0: missing required key (start: " +
                     (scenario.start == StartMode::kQ0 ? "q0" : "first_point") + ")");
  }
  VectorX q = scenario.q0;
  if (scenario.start == StartMode::kQ0 || instance.path.empty()) return q;
  const IkProblem definition(instance.model, instance.rcm, scenario.solver, StartStack(instance));
  IkEvaluation problem(definition);
  Restoration restoration;
  restoration.Setup(problem);
  int iterations = 0;
  const auto deadline = DeadlineAfter(kStartSearchSeconds);
  const auto out_of_time = [&] { return std::chrono::steady_clock::now() >= deadline; };
  if (!restoration.Run(instance.path.front(), q, iterations, out_of_time)) {
    problem.Evaluate(q, instance.path.front(), /*with_tasks=*/false);
    throw InputError(scenario.file + ": start: first_point: the solve of the first path point " +
                     "from q0 did not converge in " + std::to_string(iterations) + " iterations" +
                     (out_of_time()
                          ? " (stopped at its " + FormatNumber(kStartSearchSeconds) + " s clock)"
                          : std::string()) +
                     " (pose error " + FormatNumber(problem.pose_error()) + ", max_error " +
                     FormatNumber(scenario.solver.max_error) + "; RCM error " +
                     FormatNumber(problem.rcm_error()) + " m, rcm_error_max " +
                     FormatNumber(scenario.solver.rcm_error_max) + " m)");
  }
  return HoldConstraints(instance, q, "first_point");
}

TrackResult TrackPath(IkSolver& solver, const ScenarioInstance& instance) {
  return TrackPath(solver, instance, StartConfiguration(instance));
}

namespace {
// TrackPath's solver against the scenario: its chain, and an RCM on the
// same shaft exactly when the scenario has one (a solver set up without the
// RCM had tracked an RCM scenario "converged" with the shaft 54-78 mm off
// the trocar, its RCM errors reported as 0).
void CheckSolverForScenario(const IkSolver& solver, const ScenarioInstance& instance) {
  const IkProblem& problem = solver.problem();
  const std::string where = "TrackPath (" + instance.scenario.name + ", " +
                            std::string(solver.name()) + "): the solver was set up ";
  if (!problem.model().SameKinematics(instance.model)) {
    throw InputError(
        where + "for another chain (" + problem.model().base_link() + " -> " +
        problem.model().tip_link() + ", " + std::to_string(problem.model().num_frames()) +
        " frames) than the scenario's (" + instance.model.base_link() + " -> " +
        instance.model.tip_link() + ", " + std::to_string(instance.model.num_frames()) +
        " frames; or the same links with other origins, axes or limits); SetupForScenario "
        "sets it up for the scenario");
  }
  if (problem.has_rcm() != instance.rcm.has_value()) {
    throw InputError(where +
                     (instance.rcm ? "without an RCM, and the scenario has one"
                                   : "with an RCM, and the scenario has none") +
                     "; SetupForScenario sets it up for the scenario");
  }
  if (instance.rcm && (problem.rcm()->pre_frame != instance.rcm->pre_frame ||
                       problem.rcm()->post_frame != instance.rcm->post_frame)) {
    const auto link = [&](int frame) {
      return instance.model.frames()[static_cast<std::size_t>(frame)].link;
    };
    throw InputError(where + "with the shaft " + link(problem.rcm()->pre_frame) + " -> " +
                     link(problem.rcm()->post_frame) + ", the scenario's is " +
                     link(instance.rcm->pre_frame) + " -> " + link(instance.rcm->post_frame));
  }
}
}  // namespace

TrackResult TrackPath(IkSolver& solver, const ScenarioInstance& instance, const VectorX& start) {
  const Model& model = instance.model;
  TrackResult result;
  TrackSummary& s = result.summary;
  s.scenario = instance.scenario.name;
  s.solver = std::string(solver.name());
  s.manipulability = solver.settings().manipulability;
  s.points = static_cast<int>(instance.path.size());
  s.min_manipulability = std::numeric_limits<double>::infinity();
  // The scenario's clearance at each returned q, by its own stack: a solver
  // set up without the scenario's constraints had reported none (7 points
  // 7.4 mm inside the sphere of kc1_helix_sphere, "converged"; a helper's sweep).
  const std::optional<Stack> scenario_stack = ScenarioStack(instance, solver.default_layout());
  s.has_clearance = scenario_stack && scenario_stack->Has("distance");
  std::optional<IkProblem> clearance_problem;
  std::optional<IkEvaluation> clearance;
  if (s.has_clearance) {
    clearance_problem.emplace(model, instance.rcm, solver.settings(), scenario_stack);
    clearance.emplace(*clearance_problem);
  }
  s.min_clearance_m = std::numeric_limits<double>::infinity();

  CheckSolverForScenario(solver, instance);
  instance.model.CheckConfiguration(start, "start");
  VectorX seed = start;
  const bool common_seed = instance.scenario.seeding == SeedingMode::kCommon;
  SolveResult solve;
  solve.q.resize(model.num_joints());
  std::vector<double> times;
  times.reserve(instance.path.size());
  long total_iterations = 0;
  const std::optional<RcmSpec>& rcm = instance.scenario.rcm;
  const bool moving_trocar = rcm && rcm->motion;
  result.moving_trocar = moving_trocar;
  // `seeding: predicted`: the seed is predicted from the last two points when
  // both met the tolerances; the prediction's time counts in the point's.
  std::optional<SeedPredictor> predictor;
  if (instance.scenario.seeding == SeedingMode::kPredicted) predictor.emplace(solver.problem());
  VectorX last = seed, predicted_seed = seed;
  int met_in_a_row = 0;  // points up to i - 1 that met the tolerances: seed, last
  // Phase 2's state, carried like the seed (IkSolver::Solve). The default
  // one starts afresh, as no state does: tau = 1 and a model of no size.
  OptimisationState carried;
  // The seeds before the current one, for the retry of a point that fails
  // against the joint limits (header): a ring of the last retry_seeds
  // converged q and their phase-2 states.
  const int retry_seeds = common_seed ? 0 : instance.scenario.retry_seeds;
  std::vector<VectorX> earlier_q(static_cast<std::size_t>(retry_seeds),
                                 VectorX::Zero(model.num_joints()));
  std::vector<OptimisationState> earlier_state(static_cast<std::size_t>(retry_seeds));
  int earlier_count = 0, earlier_next = 0;
  VectorX escape(model.num_joints());  // LimitEscapeSeed's seed, unused: its return decides
  SolveResult retry;
  retry.q.resize(model.num_joints());
  Data data(model);  // for the shaft fraction at each returned q, outside the timing
  RcmState rcm_state(model);
  std::optional<RcmGeometry> at_point = instance.rcm;  // its trocar set per point
  // The scenario's trocar, whatever the solver was set up with (a solver
  // set up with another one had reported its own RCM errors, 7e-8 m where
  // the scenario's trocar was 48 mm off the shaft; a helper's sweep).
  if (rcm && !moving_trocar) solver.SetTrocar(rcm->TrocarAt(0));
  for (std::size_t i = 0; i < instance.path.size(); ++i) {
    if (moving_trocar) solver.SetTrocar(rcm->TrocarAt(static_cast<int>(i)));
    double predict_us = 0.0;
    const bool predict = predictor && met_in_a_row >= 2;
    if (predict) {
      const auto clock_start = std::chrono::steady_clock::now();
      if (moving_trocar) predictor->SetTrocar(rcm->TrocarAt(static_cast<int>(i - 1)));
      predictor->Predict(instance.path[i - 1], last, seed, predicted_seed);
      predict_us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - clock_start)
              .count();
    }
    solver.Solve(instance.path[i], predict ? predicted_seed : seed, solve, &carried);
    solve.solve_time_us += predict_us;
    int earlier_seed = 0;
    if (!MetTolerances(solve.status) && met_in_a_row > 0 && earlier_count > 0 &&
        IkSolver::LimitEscapeSeed(model, seed, solve.q, escape)) {
      int iterations = solve.iterations, limit_clamps = solve.limit_clamps;
      double solve_us = solve.solve_time_us;
      bool clock_cut = solve.clock_cut;
      for (int back = 1; back <= earlier_count; ++back) {
        const std::size_t slot =
            static_cast<std::size_t>((earlier_next - back + retry_seeds) % retry_seeds);
        solver.Solve(instance.path[i], earlier_q[slot], retry, &earlier_state[slot]);
        iterations += retry.iterations;
        limit_clamps += retry.limit_clamps;
        solve_us += retry.solve_time_us;
        clock_cut |= retry.clock_cut;
        if (MetTolerances(retry.status)) {
          std::swap(solve, retry);
          earlier_seed = back;
          break;
        }
      }
      solve.iterations = iterations;
      solve.limit_clamps = limit_clamps;
      solve.solve_time_us = solve_us;
      solve.clock_cut = clock_cut;
    }
    PointRecord p;
    p.index = static_cast<int>(i);
    p.status = solve.status;
    p.iterations = solve.iterations;
    p.solve_us = solve.solve_time_us;
    p.manipulability = solve.manipulability;
    p.rcm_error_m = solve.rcm_error;
    p.pose_error = solve.pose_error;
    p.limit_violation = solve.limit_violation;
    p.limit_clamps = solve.limit_clamps;
    p.clock_cut = solve.clock_cut;
    p.earlier_seed = earlier_seed;
    p.min_clearance_m = std::numeric_limits<double>::infinity();
    if (clearance && solve.q.allFinite()) {
      clearance->Evaluate(solve.q, instance.path[i], /*with_tasks=*/false);
      p.min_clearance_m = clearance->min_clearance();
    }
    p.trocar = rcm ? rcm->TrocarAt(static_cast<int>(i)) : Vector3::Zero();
    p.q = solve.q;
    p.shaft_fraction = std::numeric_limits<double>::quiet_NaN();
    double beyond_shaft = 0.0;  // m, the trocar's projection past an end
    if (at_point && p.q.allFinite()) {
      at_point->p_trocar_B = p.trocar;
      ForwardKinematics(model, data, p.q);
      if (ComputeRcm(model, data, *at_point, rcm_state, /*with_jacobian=*/false)) {
        p.shaft_fraction = rcm_state.shaft_fraction;
        beyond_shaft = rcm_state.beyond_shaft;
      }
    }
    if (MetTolerances(solve.status)) {  // the point seeds the next one
      if (!common_seed) {
        if (retry_seeds > 0) {
          earlier_q[static_cast<std::size_t>(earlier_next)] = seed;
          earlier_state[static_cast<std::size_t>(earlier_next)] = carried;
          earlier_next = (earlier_next + 1) % retry_seeds;
          earlier_count = std::min(earlier_count + 1, retry_seeds);
        }
        last = seed;
        seed = solve.q;  // both meet the tolerances (re-checked by Solve)
        carried = solve.optimisation;
      }
      ++met_in_a_row;
      ++(solve.status == SolveStatus::kConverged ? s.converged : s.fallback);
    } else {
      met_in_a_row = 0;
    }
    s.joint_limit_violations += p.limit_violation ? 1 : 0;
    s.limit_clamps += p.limit_clamps;
    s.clock_cut_points += p.clock_cut ? 1 : 0;
    s.earlier_seed_points += p.earlier_seed > 0 ? 1 : 0;
    s.avg_manipulability += p.manipulability;
    s.max_manipulability = std::max(s.max_manipulability, p.manipulability);
    s.min_manipulability = std::min(s.min_manipulability, p.manipulability);
    if (std::isfinite(p.rcm_error_m)) {
      s.avg_rcm_error_m += p.rcm_error_m;
      s.max_rcm_error_m = std::max(s.max_rcm_error_m, p.rcm_error_m);
    } else {
      ++s.rcm_undefined_points;
    }
    s.rcm_beyond_shaft_points += beyond_shaft > instance.scenario.solver.rcm_error_max ? 1 : 0;
    if (std::isfinite(p.min_clearance_m)) {
      s.min_clearance_m = std::min(s.min_clearance_m, p.min_clearance_m);
      s.clearance_violations += p.min_clearance_m < -instance.scenario.solver.max_error ? 1 : 0;
    }
    s.avg_pose_error += p.pose_error;
    s.max_pose_error = std::max(s.max_pose_error, p.pose_error);
    total_iterations += p.iterations;
    times.push_back(p.solve_us);
    if (!result.points.empty()) {
      const double step = (p.q - result.points.back().q).lpNorm<Eigen::Infinity>();
      if (step > s.max_joint_step || s.max_joint_step_point < 0) {
        s.max_joint_step = step;
        s.max_joint_step_point = p.index;
      }
    }
    result.points.push_back(std::move(p));
  }
  if (s.points > 0) {
    const double count = static_cast<double>(s.points);
    s.avg_manipulability /= count;
    if (s.rcm_undefined_points < s.points) {
      s.avg_rcm_error_m /= static_cast<double>(s.points - s.rcm_undefined_points);
    } else {
      s.avg_rcm_error_m = s.max_rcm_error_m = std::numeric_limits<double>::quiet_NaN();
    }
    s.avg_pose_error /= count;
    s.avg_iterations = static_cast<double>(total_iterations) / count;
  } else {
    s.min_manipulability = 0.0;
  }
  if (!std::isfinite(s.min_clearance_m))
    s.min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  s.solve_us = SummariseTimes(std::move(times));
  return result;
}

void SetupForScenario(IkSolver& solver, const ScenarioInstance& instance,
                      const SolverSettings& settings) {
  solver.Setup(instance.model, instance.rcm, settings,
               ScenarioStack(instance, solver.default_layout()));
}

void WritePointsCsv(const TrackResult& result, std::ostream& out) {
  const bool moving_trocar = result.moving_trocar;
  const int n = result.points.empty() ? 0 : static_cast<int>(result.points.front().q.size());
  out << "index,status,iterations,solve_us,manipulability,rcm_error_m,pose_error,limit_violation,"
         "min_clearance_m";
  if (moving_trocar) out << ",trocar_x,trocar_y,trocar_z";
  for (int j = 1; j <= n; ++j) out << ",q_" << j;
  out << "\n" << std::setprecision(17);
  for (const PointRecord& p : result.points) {
    out << p.index << ',' << ToString(p.status) << ',' << p.iterations << ',' << p.solve_us << ','
        << p.manipulability << ',' << p.rcm_error_m << ',' << p.pose_error << ','
        << (p.limit_violation ? 1 : 0) << ',';
    if (std::isfinite(p.min_clearance_m)) out << p.min_clearance_m;  // empty without constraints
    if (moving_trocar) out << ',' << p.trocar.x() << ',' << p.trocar.y() << ',' << p.trocar.z();
    for (int j = 0; j < n; ++j) out << ',' << p.q[j];
    out << "\n";
  }
}

}  // namespace rcmik
