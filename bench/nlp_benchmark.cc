// One path point per NLP backend: the 2nd point of the RCM helix, seeded
// with the converged 1st, on KC-1 and KC-2, manipulability on and off, with
// the scenario's settings (10 ms budget). Before each timed solve the 1st
// point is solved again from its solution (not timed), so that a backend's
// warm state (Ipopt's multipliers) is the previous path point's, as in
// tracking, not the timed point's own.
// `ipopt` also runs with the measured alternatives to its defaults
// (IpoptOptions, docs/nlp_solvers.md): the limited-memory Hessian, and the
// options before the profile (limited memory, adaptive mu, mu_init 0.1, tol
// 1e-8, no warm start).
// Usage: nlp_benchmark --benchmark_format=json --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <functional>
#include <memory>
#include <string>

#include "rcmik/solvers/nlp/ipopt_solver.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"

namespace {

using MakeSolver = std::function<std::unique_ptr<rcmik::IkSolver>()>;

void BM_NlpPoint(benchmark::State& state, const MakeSolver& make, const std::string& scenario_name,
                 bool manipulability) {
  rcmik::Scenario scenario =
      rcmik::LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + scenario_name + ".yaml");
  scenario.solver.manipulability = manipulability;
  const rcmik::ScenarioInstance instance = rcmik::InstantiateScenario(scenario);
  // The seed: the 1st point solved without a time limit.
  rcmik::SolverSettings seed_settings = instance.scenario.solver;
  seed_settings.max_time_ms = 1e4;
  std::unique_ptr<rcmik::IkSolver> seed_solver = make();
  seed_solver->Setup(instance.model, instance.rcm, seed_settings);
  rcmik::SolveResult first, previous, result;
  seed_solver->Solve(instance.path[0], instance.scenario.q0, first);
  if (first.status != rcmik::SolveStatus::kConverged) {
    state.SkipWithError("the first point did not converge");
    return;
  }
  std::unique_ptr<rcmik::IkSolver> solver = make();
  solver->Setup(instance.model, instance.rcm, instance.scenario.solver);
  int converged = 0, runs = 0;
  for (auto _ : state) {
    state.PauseTiming();
    solver->Solve(instance.path[0], first.q, previous);
    state.ResumeTiming();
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
  rcmik::IpoptOptions limited_memory;
  limited_memory.hessian = rcmik::IpoptOptions::Hessian::kLimitedMemory;
  rcmik::IpoptOptions before_profile = limited_memory;
  before_profile.adaptive_mu = true;
  before_profile.mu_init = 0.1;
  before_profile.tol = 1e-8;
  before_profile.warm_start = false;
  const auto ipopt = [](const rcmik::IpoptOptions& options) -> MakeSolver {
    return [options] { return std::make_unique<rcmik::IpoptSolver>(options); };
  };
  const auto registered = [](const std::string& name) -> MakeSolver {
    return [name] { return rcmik::CreateSolver(name); };
  };
  const std::pair<std::string, MakeSolver> solvers[] = {
      {"ipopt", registered("ipopt")},
      {"ipopt_limited_memory", ipopt(limited_memory)},
      {"ipopt_before_profile", ipopt(before_profile)},
      {"nlopt", registered("nlopt")},
      {"ceres", registered("ceres")},
  };
  for (const auto& [solver, make] : solvers) {
    for (const char* scenario : {"kc1_helix_rcm", "kc2_helix_rcm"}) {
      for (bool m : {true, false}) {
        const std::string name = "NlpPoint/" + solver + "/" + scenario +
                                 (m ? "/manipulability_on" : "/manipulability_off");
        benchmark::RegisterBenchmark(name.c_str(), BM_NlpPoint, make, scenario, m)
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
