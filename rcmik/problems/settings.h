// Gains and budgets of one IK run: the scenario file's `solver:` section.
// Defaults are the paper's Table I and the authors' benchmark settings
// (docs/scenarios.md "Gain mapping" explains each and how the authors'
// factors map here).
#pragma once

#include <array>
#include <string>

namespace rcmik {

// Task weights K_t, residual gains K_r, damping K_d and slack weights K_w
// (eq. 1). Index 1 is the RCM level, 2 the pose + manipulability level.
struct TaskGains {
  double K_t1 = 1.0;  // weight of the RCM task
  double K_t2 = 1.0;  // weight of the pose task
  double K_t3 =
      1e-6;  // weight of the manipulability row (authors: 0.01 * 0.01^2; KC-2 0.001 * 0.01^2)
  double K_r1 = 1.0;   // RCM residual gain: b_1 = K_r1 (p_trocar - p_rcm)
  double K_r2 = 1.0;   // pose residual gain: b_2 = K_r2 e_ee
  double K_r3 = 2.5;   // manipulability target gain: b_3 = K_r3 m (authors: 0.025 / 0.01)
  double K_d1 = 1e-5;  // damping of level 1
  double K_d2 = 1e-9;  // damping of level 2 and below
  // Joint-limit slack weights. Table I has 1e-5, which makes the slack nearly
  // free: steps leave the limits, are clamped and stall. rcmik's default 1e4
  // makes the limits nearly hard (docs/scenarios.md "Gain mapping").
  double K_w1 = 1e4;  // joint-limit slack weight, level 1
  double K_w2 = 1e4;  // joint-limit slack weight, level 2 and below

  // Empty if valid, else a message naming the field (all must be finite, >= 0;
  // K_d1, K_d2, K_w1, K_w2 > 0 so that every QP is strictly convex).
  std::string Validate() const;
};

// The ten gains by their scenario-file names (solver.gains.K_t1, ...): the
// one table read by the scenario parser, Validate, paper_tables.yaml and
// rcmik compare's report. `positive`: must be > 0 (the damping and slack
// weights, so that every QP is strictly convex), else >= 0.
struct GainField {
  const char* name;
  double TaskGains::*value;
  bool positive;
};
extern const std::array<GainField, 10> kGainFields;

struct SolverSettings {
  TaskGains gains;
  double dt = 1.0;              // s, step of q <- q + qdot dt (authors: 1)
  double max_error = 1e-5;      // pose error |log6| below which a point has converged
  double rcm_error_max = 1e-5;  // m, RCM error below which a point has converged
  int max_iterations = 10000;   // per path point
  double max_time_ms = 10.0;    // per path point, wall clock
  bool manipulability = true;   // optimise manipulability (the paper's "with optimization")
  // rcmik addition: largest joint change per iteration, |qdot dt|_inf (rad or m).
  // A longer step is scaled down as a whole (its direction, and so the task
  // priorities, are kept): the linearised tasks hold only near q.
  double max_step = 0.2;
  // rcmik addition: at most this many manipulability iterations per path point
  // for the differential solvers (the optimisation phase of IkSolver::Solve,
  // docs/manipulability.md); 0 optimises nothing.
  int manipulability_steps = 20;
  // rcmik addition: phase 2 of a solver whose objectives have a level of
  // their own (hqp3) adds a secant (BFGS) model of their curvature to that
  // level, carried along the path (SecantModel, rcmik/solvers/secant_model.h;
  // docs/manipulability.md). false: the paper's linearised row alone.
  bool objective_curvature = true;

  std::string Validate() const;  // empty if valid, else a message naming the field
};

}  // namespace rcmik
