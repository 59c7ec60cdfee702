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
#include <string>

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

// Phase 2's trust region is carried along a path like the seed: TrackPath
// equals, bit for bit, a loop that passes each point's
// SolveResult::objective_scale to the next Solve, and differs from one that
// restarts it at 1; a scale outside (0, 1] is taken as 1.
TEST(OptimisationPhase, TrustRegionIsCarriedAlongAPath) {
  for (const char* scenario_name : {"iiwa_insertion_helix_rcm", "kc2_helix_rcm"}) {
    Scenario scenario =
        LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + scenario_name + ".yaml");
    scenario.solver.max_time_ms = 1e4;
    scenario.solver.manipulability = true;
    const ScenarioInstance instance = InstantiateScenario(scenario, kPathPoints);
    for (const char* solver_name : {"hqp", "wqp", "nsp"}) {
      auto solver = CreateSolver(solver_name);
      SetupForScenario(*solver, instance, scenario.solver);
      const TrackResult tracked = TrackPath(*solver, instance);
      int differing = 0;
      for (bool carry : {true, false}) {
        VectorX seed = StartConfiguration(instance);
        double scale = 1.0;
        SolveResult result;
        for (int i = 0; i < kPathPoints; ++i) {
          solver->Solve(instance.path[i], seed, result, scale);
          const std::string where = std::string(scenario_name) + " " + solver_name + " point " +
                                    std::to_string(i) + (carry ? " carried" : " restarted");
          EXPECT_GT(result.objective_scale, 0.0) << where;
          EXPECT_LE(result.objective_scale, 1.0) << where;
          if (carry) {
            EXPECT_EQ(result.q, tracked.points[i].q) << where;
          } else {
            differing += result.q != tracked.points[i].q ? 1 : 0;
          }
          if (result.status == SolveStatus::kConverged) {
            seed = result.q;
            if (carry) scale = result.objective_scale;
          }
        }
      }
      EXPECT_GT(differing, 0) << scenario_name << " " << solver_name;
      // Out of (0, 1]: the same solve as from 1.
      SolveResult from_one, other;
      const VectorX start = StartConfiguration(instance);
      solver->Solve(instance.path[1], start, from_one, 1.0);
      for (double bad : {0.0, -1.0, 2.0, std::nan("")}) {
        solver->Solve(instance.path[1], start, other, bad);
        EXPECT_EQ(other.q, from_one.q) << solver_name << " scale " << bad;
      }
    }
  }
}

}  // namespace
}  // namespace rcmik
