// Following a scenario's path point by point with one solver, and the
// metrics every comparison reports (`rcmik track`, `rcmik compare`).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/solver.h"

namespace rcmik {

struct PointRecord {
  int index = 0;
  SolveStatus status = SolveStatus::kNumericalError;
  int iterations = 0;
  double solve_us = 0.0;
  double manipulability = 0.0;
  double rcm_error_m = 0.0;
  double pose_error = 0.0;
  bool limit_violation = false;  // SolveResult::limit_violation (the solver's own q)
  bool clock_cut = false;        // SolveResult::clock_cut
  int limit_clamps = 0;
  // > 0: the point failed from the last converged q and was solved from the
  // converged q of the point this many before that one (Scenario::retry_seeds);
  // its iterations and solve_us count every attempt.
  int earlier_seed = 0;
  double min_clearance_m = 0.0;      // SolveResult::min_clearance (+inf without constraints)
  Vector3 trocar = Vector3::Zero();  // the point's trocar (m, base frame; zero without RCM)
  // Where p_rcm, the shaft line's point nearest the trocar, lies at q: 0 at
  // p_pre, 1 at p_post (NaN without an RCM or where it is undefined).
  double shaft_fraction = 0.0;
  VectorX q;
};

struct TimingSummary {
  double mean = 0.0, median = 0.0, p95 = 0.0, max = 0.0;  // microseconds
};

struct TrackSummary {
  std::string scenario, solver;
  bool manipulability = false;
  int points = 0;
  int converged = 0;  // kConverged: the solver itself converged
  int fallback = 0;   // kFallback: the tolerances met by the restoration fallback
  double avg_manipulability = 0.0, max_manipulability = 0.0, min_manipulability = 0.0;
  // Over the points whose RCM error at the returned q is finite (NaN if
  // none); rcm_undefined_points counts the others (+inf: the shaft frames
  // coincide, numerical_error, or the error overflows, e.g. a trocar moved
  // to 1e300 m).
  double avg_rcm_error_m = 0.0, max_rcm_error_m = 0.0;
  int rcm_undefined_points = 0;
  // Points whose trocar projects past an end of the segment between the
  // shaft links (shaft_fraction outside [0, 1]: a trocar past the wrist, or
  // behind p_pre) by more than the RCM tolerance (rcm_error_max): the
  // instrument out of the port. The RCM error measures the trocar to that
  // segment (RcmState::segment_error), so such a point does not meet the
  // RCM. (One held at the end, as a strict solver holds a conflict's, has
  // shaft_fraction 1 give or take rounding and does not count.)
  int rcm_beyond_shaft_points = 0;
  // The largest joint motion between consecutive points' returned q,
  // max_k |q_k - q_k-1|_inf (rad; m for a prismatic joint), and its k (-1
  // with fewer than two points): the optimisation, or an NLP backend's
  // whole solve, may move a redundant arm along its self-motion between two
  // close targets (a helper's sweep: 1-2.3 rad between points 12 mm apart),
  // which no error shows.
  double max_joint_step = 0.0;
  int max_joint_step_point = -1;
  // Points that met the tolerances from an earlier point's q only
  // (PointRecord::earlier_seed > 0).
  int earlier_seed_points = 0;
  // With distance tasks or constraints (has_clearance): the smallest
  // clearance over the points (PointRecord::min_clearance_m; NaN if no point
  // has one), and the points below -max_error, the tolerance within which a
  // converged point meets an inequality, so that none of them is one.
  bool has_clearance = false;
  double min_clearance_m = 0.0;
  int clearance_violations = 0;
  double avg_pose_error = 0.0, max_pose_error = 0.0;
  // Points whose solver's own q left the limits (> 1e-9) before Solve
  // clamped it (SolveResult::limit_violation); the returned q never does.
  int joint_limit_violations = 0;
  int limit_clamps = 0;  // solver steps that had to be clamped to the limits
  // Points a stage of which the clock decided (SolveResult::clock_cut): with
  // none, the run's numbers but the times are the same on every run.
  int clock_cut_points = 0;
  double avg_iterations = 0.0;
  TimingSummary solve_us;
};

struct TrackResult {
  std::vector<PointRecord> points;
  TrackSummary summary;
  bool moving_trocar = false;  // the scenario's trocar moves (rcm.motion)
};

// The configuration every solver starts the path from, the one place that
// decides (docs/scenarios.md, key `start`): q0; with `start: first_point` the
// first path point solved once from q0 by the Levenberg-Marquardt restoration
// of rcmik/solvers/restoration.h (the stack's hard rows, no objective); with
// `start: auto` (the default without q0) the first path point solved from the
// joint-range midpoints and seeded restarts, the converged attempt whose
// solve follows the most of the rest of the path chosen (unless `seeding:
// common`), then one clear of the joint limits, then the highest
// manipulability (SearchStart, rcmik/solvers/start_search.h, default
// options with the path). A start so found that crosses
// one of the scenario's inequalities (a distance constraint) is then moved back by the strict hqp
// on the scenario's stack (manipulability off, kStartBudgetMs), so that it
// holds them. Deterministic, so the same for every solver. Throws
// InputError "<file>: start: first_point: ..." / "<file>: start: auto: ..."
// (with the pose and RCM errors of the closest attempt) if no solve converges.
VectorX StartConfiguration(const ScenarioInstance& instance);
// The wall-clock budget of that hqp solve (ms): large, so that its iteration
// budget decides; the start is computed outside every solver's timing.
inline constexpr double kStartBudgetMs = 1e5;

// Solves every path point in order: each is seeded with the last converged
// or fallback solution (both meet the tolerances; the first with
// StartConfiguration), so a failed point does not poison the next, and
// starts phase 2 from that solution's state (SolveResult::optimisation: its
// trust region and curvature model; none for the first); with
// `seeding: common` (SeedingMode::kCommon) every point is seeded with
// StartConfiguration (independent targets); with `seeding: predicted`, once
// the last two points met the tolerances, with the last solution moved by the
// task-space part of the last motion (SeedPredictor,
// rcmik/solvers/seed_predictor.h; its time counts in the point's solve_us).
// A point that fails right after a converged one, with a joint held at a
// limit at its q that the seed does not already hold a quarter of its range
// inside (IkSolver::LimitEscapeSeed: the corner escape would move it), is
// solved again from the converged q (and phase-2 state) of up to Scenario::retry_seeds earlier
// points, most recent first, until one attempt meets the tolerances: the
// optimisation can move the arm along its self-motion into joint limits
// where the path ahead cannot be followed, and the points before that drift
// lie outside that dead end (docs/manipulability.md "Dead ends of the
// optimisation"). Each attempt has the solver's budgets; the point's
// iterations and solve_us count them all.
// `solver` must be set up for the scenario's chain, with an RCM on its shaft
// exactly when the scenario has one (SetupForScenario does it; throws
// InputError otherwise); its trocar is set to the scenario's (at every point
// for a moving one), and stays so after the call.
TrackResult TrackPath(IkSolver& solver, const ScenarioInstance& instance);
// Same from `start`, StartConfiguration(instance) computed once by a caller
// that tracks the scenario with several solvers (compare, suite): for
// `start: auto` that is up to 16 solves of the first point, each converged
// one followed along the path, per run.
TrackResult TrackPath(IkSolver& solver, const ScenarioInstance& instance, const VectorX& start);

// Sets `solver` up for the scenario: its chain, RCM, `settings` and the
// scenario's task stack (ScenarioStack for the solver's default layout).
// Throws InputError if the solver cannot take the stack.
void SetupForScenario(IkSolver& solver, const ScenarioInstance& instance,
                      const SolverSettings& settings);

// points.csv: header, then index,status,iterations,solve_us,manipulability,
// rcm_error_m,pose_error,limit_violation,min_clearance_m[,trocar_x,trocar_y,
// trocar_z],q_1..q_n (status: ToString; limit_violation: 1 if the solver's
// own q left the joint limits before the final clamp, else 0;
// min_clearance_m: the smallest distance minus min over the distance tasks
// and constraints, m, negative when violated, empty without any; the trocar
// columns only when the trocar moves; q in chain order, as returned, within
// the limits).
void WritePointsCsv(const TrackResult& result, std::ostream& out);

// Mean, median, 95th percentile (linear interpolation) and max of solve times.
TimingSummary SummariseTimes(std::vector<double> times_us);

}  // namespace rcmik
