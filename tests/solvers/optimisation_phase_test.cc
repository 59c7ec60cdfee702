// The manipulability optimisation never costs a point its convergence
// (IkSolver's three phases, solver.h): at every path point, from the same
// seed, a differential solver that converges with the optimisation off must
// converge with it on, within the same iteration budget, also when that
// budget is so tight (2-10 iterations) that the optimisation and the
// correction after it compete for it; on KC-2 and on robots of the robot
// set, with and without an RCM. The optimisation must raise m at some points,
// so that its phase ran. (Measured: no case here fails even when phase 1
// may hand over at any budget, kHandoverBudget = 1; phase 3 converged in one
// step wherever phase 2 ran.) And phase 2's trust region is carried along a
// path as the seed is.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/model.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"

namespace rcmik {
namespace {

constexpr int kPathPoints = 12;

TEST(OptimisationPhase, NeverCostsAPointItsConvergence) {
  int optimised_points = 0;
  for (const char* scenario_name :
       {"kc2_helix_rcm", "ur5e_wrist_lissajous", "panda_wrist_helix_rcm", "xarm7_wrist3_helix_rcm",
        "iiwa_insertion_helix_rcm"}) {
    Scenario scenario =
        LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + scenario_name + ".yaml");
    // Iterations decide, not the machine's load.
    scenario.solver.max_time_ms = 1e4;
    const ScenarioInstance instance = InstantiateScenario(scenario, kPathPoints);
    const VectorX start = StartConfiguration(instance);
    for (const char* solver_name : {"hqp", "hqp3", "wqp", "nsp"}) {
      for (int max_iterations : {2, 3, 4, 6, 10000}) {
        SolverSettings off = scenario.solver;
        off.manipulability = false;
        off.max_iterations = max_iterations;
        SolverSettings on = off;
        on.manipulability = true;
        auto without = CreateSolver(solver_name);
        auto with = CreateSolver(solver_name);
        SetupForScenario(*without, instance, off);
        SetupForScenario(*with, instance, on);
        // Each point from the last converged q of the run without optimisation.
        VectorX seed = start;
        SolveResult a, b;
        for (int i = 0; i < kPathPoints; ++i) {
          without->Solve(instance.path[i], seed, a);
          with->Solve(instance.path[i], seed, b);
          const std::string where = std::string(scenario_name) + " " + solver_name +
                                    " max_iterations " + std::to_string(max_iterations) +
                                    " point " + std::to_string(i);
          if (a.status == SolveStatus::kConverged) {
            EXPECT_EQ(b.status, SolveStatus::kConverged) << where << ": " << b.message;
            seed = a.q;
          }
          // (An unconverged strict solve may overrun the budget by its
          // top-level hold steps, solver.h.)
          if (b.status == SolveStatus::kConverged) {
            EXPECT_LE(b.iterations, max_iterations) << where;
          }
          if (b.status == SolveStatus::kConverged && a.status == SolveStatus::kConverged &&
              b.manipulability > a.manipulability * (1.0 + 1e-6)) {
            ++optimised_points;
          }
        }
      }
    }
  }
  EXPECT_GT(optimised_points, 20);
}

// Phase 2's state (trust region and, for hqp3, the secant model of the
// objective's curvature) is carried along a path like the seed: TrackPath
// equals, bit for bit, a loop that passes each point's
// SolveResult::optimisation to the next Solve, and differs from one that
// starts every point afresh; a scale outside (0, 1] is taken as 1, and a
// model of another size as none.
TEST(OptimisationPhase, StateIsCarriedAlongAPath) {
  for (const char* scenario_name : {"iiwa_insertion_helix_rcm", "kc2_helix_rcm"}) {
    Scenario scenario =
        LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + scenario_name + ".yaml");
    scenario.solver.max_time_ms = 1e4;
    scenario.solver.manipulability = true;
    const ScenarioInstance instance = InstantiateScenario(scenario, kPathPoints);
    const int n = instance.model.num_joints();
    for (const char* solver_name : {"hqp", "hqp3", "wqp", "nsp"}) {
      auto solver = CreateSolver(solver_name);
      SetupForScenario(*solver, instance, scenario.solver);
      // Only hqp3 has a level of objectives alone (the manipulability level).
      const bool models_curvature = std::string(solver_name) == "hqp3";
      const TrackResult tracked = TrackPath(*solver, instance);
      int differing = 0;
      for (bool carry : {true, false}) {
        VectorX seed = StartConfiguration(instance);
        OptimisationState state;
        bool has_state = false;
        SolveResult result;
        for (int i = 0; i < kPathPoints; ++i) {
          solver->Solve(instance.path[i], seed, result, has_state ? &state : nullptr);
          const std::string where = std::string(scenario_name) + " " + solver_name + " point " +
                                    std::to_string(i) + (carry ? " carried" : " afresh");
          EXPECT_GT(result.optimisation.objective_scale, 0.0) << where;
          EXPECT_LE(result.optimisation.objective_scale, 1.0) << where;
          // A model is learnt within the first point's phase 2 (or not at all).
          if (!models_curvature) {
            EXPECT_TRUE(result.optimisation.curvature.empty()) << where;
          }
          if (models_curvature && i > 0) {
            EXPECT_FALSE(result.optimisation.curvature.empty()) << where;
          }
          if (carry) {
            EXPECT_EQ(result.q, tracked.points[i].q) << where;
          } else {
            differing += result.q != tracked.points[i].q ? 1 : 0;
          }
          if (result.status == SolveStatus::kConverged) {
            seed = result.q;
            if (carry) {
              state = result.optimisation;
              has_state = true;
            }
          }
        }
        // Passing the result's own state as the start is allowed (aliasing).
        if (carry) {
          SolveResult again = result;
          solver->Solve(instance.path.back(), seed, again, &again.optimisation);
          SolveResult copy = result;
          const OptimisationState start = result.optimisation;
          solver->Solve(instance.path.back(), seed, copy, &start);
          EXPECT_EQ(again.q, copy.q) << scenario_name << " " << solver_name;
        }
      }
      EXPECT_GT(differing, 0) << scenario_name << " " << solver_name;
      // Out of (0, 1], or a model of another size: the same solve as afresh.
      SolveResult afresh, other;
      const VectorX start = StartConfiguration(instance);
      solver->Solve(instance.path[1], start, afresh);
      for (double bad : {0.0, -1.0, 2.0, std::nan("")}) {
        OptimisationState state;
        state.objective_scale = bad;
        state.curvature.Resize(n + 1);
        solver->Solve(instance.path[1], start, other, &state);
        EXPECT_EQ(other.q, afresh.q) << solver_name << " scale " << bad;
      }
    }
  }
}

// The secant model of the objective's curvature (solver.objective_curvature)
// acts where the objectives have a level of their own: with it, hqp3
// converges where it did without, climbs m as high on kc2_helix_rcm (a
// ridge of m, where the projected-gradient steps zig-zag) in fewer
// iterations; hqp, whose manipulability row shares the pose's level, is
// unchanged bit for bit.
TEST(OptimisationPhase, CurvatureModelActsWhereObjectivesHaveALevelOfTheirOwn) {
  Scenario scenario = LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/kc2_helix_rcm.yaml");
  scenario.solver.max_time_ms = 1e4;  // iterations, not the clock, decide
  scenario.solver.manipulability = true;
  const ScenarioInstance instance = InstantiateScenario(scenario, 30);
  for (const char* solver_name : {"hqp3", "hqp"}) {
    TrackResult tracked[2];
    for (bool model : {false, true}) {
      SolverSettings settings = scenario.solver;
      settings.objective_curvature = model;
      auto solver = CreateSolver(solver_name);
      SetupForScenario(*solver, instance, settings);
      tracked[model ? 1 : 0] = TrackPath(*solver, instance);
    }
    const TrackSummary& off = tracked[0].summary;
    const TrackSummary& on = tracked[1].summary;
    EXPECT_EQ(on.converged, off.converged) << solver_name;
    EXPECT_EQ(on.converged, on.points) << solver_name;
    if (std::string(solver_name) == "hqp") {
      for (std::size_t i = 0; i < tracked[0].points.size(); ++i) {
        EXPECT_EQ(tracked[1].points[i].q, tracked[0].points[i].q) << "hqp point " << i;
      }
      continue;
    }
    EXPECT_GE(on.avg_manipulability, off.avg_manipulability - 1e-4);
    EXPECT_LT(on.avg_iterations, off.avg_iterations);
    std::printf("hqp3 kc2_helix_rcm, 30 points: %.2f -> %.2f iterations, avg m %.5f -> %.5f\n",
                off.avg_iterations, on.avg_iterations, off.avg_manipulability,
                on.avg_manipulability);
  }
}

// A point whose stages the clock decided says so (SolveResult::clock_cut):
// with a budget of 1 ns every point's optimisation phase (or the point
// itself) is cut by it; with 1e6 ms the iterations decide every point, and
// none is flagged (a run is then the same on every machine).
TEST(OptimisationPhase, APointTheClockDecidedIsFlagged) {
  Scenario scenario = LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/kc1_helix_rcm.yaml");
  const ScenarioInstance base = InstantiateScenario(scenario, 4);
  for (const char* solver_name : {"hqp", "wqp", "nsp", "ipopt", "restart:hqp"}) {
    if (!SolverAvailable(solver_name)) continue;  // an optional backend that is off
    for (const double budget_ms : {1e-6, 1e6}) {
      ScenarioInstance instance = base;
      instance.scenario.solver.max_time_ms = budget_ms;
      instance.scenario.solver.manipulability = true;
      auto solver = CreateSolver(solver_name);
      SetupForScenario(*solver, instance, instance.scenario.solver);
      const TrackResult result = TrackPath(*solver, instance);
      const std::string where = std::string(solver_name) + " at " + std::to_string(budget_ms);
      for (const PointRecord& p : result.points) {
        EXPECT_EQ(p.clock_cut, budget_ms < 1.0) << where << " point " << p.index;
        if (budget_ms > 1.0) {
          EXPECT_EQ(p.status, SolveStatus::kConverged) << where;
        }
      }
      EXPECT_EQ(result.summary.clock_cut_points, budget_ms < 1.0 ? 4 : 0) << where;
    }
  }
}

// A seed whose errors are already within the band of phase 2 (a path step
// of a few tolerances: a robot of millimetres at the default tolerances, or
// loose tolerances) is corrected by one step of phase 1 before phase 2
// climbs. Handed over at once, phase 2's first step was mostly that
// correction, along which m fell, so the phase ended there and the point
// kept the correction alone (a helper's sweep: avg m 34 % below the run
// without the optimisation on a 0.1 m arm). So on the free paths m climbs
// as far with tolerances 100 times looser as with the scenario's (measured
// before: kc1_lissajous 0.432410 against 0.432933). (On an RCM path the
// looser band itself, 100 tolerances of 1e-3, lets phase 3's correction
// undo part of the climb: docs/manipulability.md.)
TEST(OptimisationPhase, ASeedWithinTheBandIsCorrectedBeforeTheClimb) {
  for (const char* scenario_name : {"kc1_lissajous", "kc2_lissajous"}) {
    Scenario scenario =
        LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + scenario_name + ".yaml");
    scenario.solver.max_time_ms = 1e4;
    double avg_m[2] = {0.0, 0.0};  // at the scenario's tolerances, at 100 times them
    for (int loose = 0; loose < 2; ++loose) {
      Scenario s = scenario;
      if (loose == 1) {
        s.solver.max_error *= 100.0;
        s.solver.rcm_error_max *= 100.0;
      }
      const ScenarioInstance instance = InstantiateScenario(s, 40);
      auto hqp = CreateSolver("hqp");
      SetupForScenario(*hqp, instance, s.solver);
      const TrackResult result = TrackPath(*hqp, instance);
      EXPECT_EQ(result.summary.converged, 40) << scenario_name << " loose " << loose;
      avg_m[loose] = result.summary.avg_manipulability;
    }
    std::printf("%s: avg m %.6f at the scenario's tolerances, %.6f at 100 times them\n",
                scenario_name, avg_m[0], avg_m[1]);
    EXPECT_GT(avg_m[1], (1.0 - 1e-4) * avg_m[0]) << scenario_name;
  }
}

}  // namespace
}  // namespace rcmik
