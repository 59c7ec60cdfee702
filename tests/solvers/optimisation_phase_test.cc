// The manipulability optimisation never costs a point its convergence
// (IkSolver's three phases, solver.h): at every path point, from the same
// seed, a differential solver that converges with the optimisation off must
// converge with it on, within the same iteration budget, also when that
// budget is so tight (2-10 iterations) that the optimisation and the
// correction after it compete for it; on KC-2 and on robots of the robot
// set, with and without an RCM. The optimisation must raise m at some points,
// so that its phase ran. (Measured: no case here fails even when phase 1
// may hand over at any budget, kHandoverBudget = 1; phase 3 converged in one
// step wherever phase 2 ran.)
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rcmik
