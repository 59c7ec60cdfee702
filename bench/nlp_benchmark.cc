// One path point per NLP backend: the 2nd point of the RCM helix, seeded
// with the converged 1st, on KC-1 and KC-2, manipulability on and off.
// Usage: nlp_benchmark --benchmark_format=json --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "solvers/registry.h"
#include "solvers/tracking.h"

namespace {

void BM_NlpPoint(benchmark::State& state, const std::string& solver_name,
                 const std::string& scenario_name, bool manipulability) {
  rcmik::Scenario scenario =
      rcmik::LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + scenario_name + ".yaml");
  scenario.solver.manipulability = manipulability;
  const rcmik::ScenarioInstance instance = rcmik::InstantiateScenario(scenario);
  std::unique_ptr<rcmik::IkSolver> solver = rcmik::CreateSolver(solver_name);
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  rcmik::SolveResult first, result;
  solver->Solve(instance.path[0], instance.scenario.q0, first);
  if (first.status != rcmik::SolveStatus::kConverged) {
    state.SkipWithError("the first point did not converge");
    return;
  }
  int converged = 0, runs = 0;
  for (auto _ : state) {
    solver->Solve(instance.path[1], first.q, result);
    benchmark::DoNotOptimize(result.q.data());
    converged += result.status == rcmik::SolveStatus::kConverged ? 1 : 0;
    ++runs;
  }
  state.counters["converged"] = runs > 0 ? static_cast<double>(converged) / runs : 0.0;
  state.counters["iterations"] = result.iterations;
  state.counters["manipulability"] = result.manipulability;
}

void Register() {
  for (const char* solver : {"ipopt", "nlopt", "ceres"}) {
    for (const char* scenario : {"kc1_helix_rcm", "kc2_helix_rcm"}) {
      for (bool m : {true, false}) {
        const std::string name = std::string("NlpPoint/") + solver + "/" + scenario +
                                 (m ? "/manipulability_on" : "/manipulability_off");
        benchmark::RegisterBenchmark(name.c_str(), BM_NlpPoint, solver, scenario, m)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Register();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
