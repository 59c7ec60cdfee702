// One path point per registered solver on the four paper scenarios,
// manipulability on and off, and one control cycle (Step) of each, in
// tracking conditions: the seed is the solver's own converged solution of the
// previous point, tracked from the scenario's start (a common seed from
// another solver would time the move onto this solver's self-motion optimum
// instead: 5 instead of 2-3 iterations for hqp with manipulability on). The
// Step cycles over the first Step of points 1..10 (their tracked seeds).
// Usage: bench/run_solver_benchmarks.sh (writes docs/solver_timings.md), or
//   solver_benchmark --benchmark_format=json --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"

namespace {

constexpr int kPoint = 10;  // the timed path point; the seed solves 0..kPoint-1

struct Fixture {
  rcmik::ScenarioInstance instance;
  rcmik::VectorX seed;                // the converged point kPoint - 1
  std::vector<rcmik::VectorX> track;  // the seeds of points 1..kPoint (points 0..kPoint-1)
};

Fixture Prepare(const std::string& solver_name, const std::string& scenario_name,
                bool manipulability) {
  rcmik::Scenario scenario =
      rcmik::LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/" + scenario_name + ".yaml");
  scenario.solver.manipulability = manipulability;
  scenario.solver.max_time_ms = 1000.0;
  Fixture f{rcmik::InstantiateScenario(scenario), {}, {}};
  f.seed = rcmik::StartConfiguration(f.instance);
  std::unique_ptr<rcmik::IkSolver> seeder = rcmik::CreateSolver(solver_name);
  seeder->Setup(f.instance.model, f.instance.rcm, f.instance.scenario.solver);
  rcmik::SolveResult r;
  for (int i = 0; i < kPoint; ++i) {
    seeder->Solve(f.instance.path[i], f.seed, r);
    if (r.status == rcmik::SolveStatus::kConverged) f.seed = r.q;
    f.track.push_back(f.seed);
  }
  return f;
}

void BM_PathPoint(benchmark::State& state, const std::string& solver_name,
                  const std::string& scenario_name, bool manipulability) {
  const Fixture f = Prepare(solver_name, scenario_name, manipulability);
  std::unique_ptr<rcmik::IkSolver> solver = rcmik::CreateSolver(solver_name);
  rcmik::SolverSettings settings = f.instance.scenario.solver;
  settings.max_time_ms = 10.0;
  solver->Setup(f.instance.model, f.instance.rcm, settings);
  rcmik::SolveResult result;
  int converged = 0, runs = 0;
  for (auto _ : state) {
    solver->Solve(f.instance.path[kPoint], f.seed, result);
    benchmark::DoNotOptimize(result.q.data());
    converged += result.status == rcmik::SolveStatus::kConverged ? 1 : 0;
    ++runs;
  }
  state.counters["converged"] = runs > 0 ? static_cast<double>(converged) / runs : 0.0;
  state.counters["solver_iterations"] = result.iterations;
}

void BM_Step(benchmark::State& state, const std::string& solver_name,
             const std::string& scenario_name, bool manipulability) {
  const Fixture f = Prepare(solver_name, scenario_name, manipulability);
  std::unique_ptr<rcmik::IkSolver> solver = rcmik::CreateSolver(solver_name);
  solver->Setup(f.instance.model, f.instance.rcm, f.instance.scenario.solver);
  // The first Step of each point 1..kPoint in turn (its seed, its target):
  // repeating one (q, target) would time the QP backend's reuse of an
  // unchanged factorisation instead of a control cycle.
  rcmik::VectorX qdot(f.seed.size());
  std::size_t i = 0;
  for (auto _ : state) {
    solver->Step(f.instance.path[i + 1], f.track[i], qdot);
    benchmark::DoNotOptimize(qdot.data());
    i = i + 1 == f.track.size() ? 0 : i + 1;
  }
}

void RegisterAll() {
  for (const std::string& solver : rcmik::SolverNames()) {
    for (const char* scenario :
         {"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous", "kc2_lissajous"}) {
      for (bool m : {false, true}) {
        const std::string suffix =
            solver + "/" + scenario + (m ? "/manipulability_on" : "/manipulability_off");
        benchmark::RegisterBenchmark(("PathPoint/" + suffix).c_str(), BM_PathPoint, solver,
                                     scenario, m)
            ->Unit(benchmark::kMicrosecond);
        benchmark::RegisterBenchmark(("Step/" + suffix).c_str(), BM_Step, solver, scenario, m)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
