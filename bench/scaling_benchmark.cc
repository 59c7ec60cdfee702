// Cost against chain length (issue 14 item 4, docs/scaling.md): on the
// synthetic chains of 9-40 joints (tests/support/synthetic_chain.h: the Gen3
// arm with a k-joint pitch/yaw tool, an RCM on its shaft, a helix of the tip
// starting at FK(q_ref)), with rcmik's default settings, manipulability
// optimisation on (m_on, the default) and off (m_off):
//   PathPoint/<solver>/<m_on|m_off>/<n>: one Solve of path point kPoint from
//     the solver's own converged point kPoint - 1, tracked from q_ref (as in
//     bench/solver_benchmark.cc), for hqp, nsp, nlopt and ipopt;
//   Step/<solver>/<m_on|m_off>/<n>: one control cycle (Step) of hqp and nsp,
//     the first of each point 1..kPoint in turn, from the tracked seeds.
// max_time_ms = 1e3 so that the iteration budget, not the clock, ends a
// solve. Counters: joints, converged (share of timed solves), solver_iterations
// (of the last one), seeds_converged (of the kPoint tracked points before),
// seed_joints_at_limits (joints of the seed within 1e-6 of a limit).
// The kinematics over the same chains are in bench/kinematics_benchmark.cc.
// Usage: bench/run_scaling_benchmarks.sh (writes docs/scaling.md).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "rcmik/solvers/registry.h"
#include "tests/support/synthetic_chain.h"

namespace rcmik {
namespace {

constexpr int kPoint = 10;             // the timed path point
constexpr double kTimeBudgetMs = 1e3;  // per point: iterations decide

const char* const kPathPointSolvers[] = {"hqp", "nsp", "nlopt", "ipopt"};
const char* const kStepSolvers[] = {"hqp", "nsp"};

SolverSettings Settings(bool manipulability) {
  SolverSettings settings;  // rcmik's defaults
  settings.manipulability = manipulability;
  settings.max_time_ms = kTimeBudgetMs;
  return settings;
}

// The chain of n joints, built once (solvers keep a reference to its model).
const testing::SyntheticChain& Chain(int n) {
  static std::map<int, std::unique_ptr<testing::SyntheticChain>> chains;
  auto& chain = chains[n];
  if (!chain) {
    chain = std::make_unique<testing::SyntheticChain>(
        testing::MakeSyntheticChain(std::string(RCMIK_DATA_DIR) + "/urdf/kc1.urdf", n, kPoint + 1));
  }
  return *chain;
}

// The seed of point kPoint for one solver: its own track of points 0..kPoint-1 from q_ref.
struct Seed {
  VectorX q;
  std::vector<VectorX> track;  // track[i]: the seed of point i + 1 (track.back() = q)
  int converged = 0;
  int at_limits = 0;  // joints within 1e-6 of a limit at q
};
const Seed& TrackedSeed(const std::string& solver_name, int n, bool manipulability) {
  static std::map<std::tuple<std::string, int, bool>, Seed> seeds;
  const auto key = std::make_tuple(solver_name, n, manipulability);
  const auto found = seeds.find(key);
  if (found != seeds.end()) return found->second;
  const testing::SyntheticChain& chain = Chain(n);
  std::unique_ptr<IkSolver> seeder = CreateSolver(solver_name);
  seeder->Setup(chain.model, chain.rcm, Settings(manipulability));
  Seed seed{chain.q_ref, {}, 0};
  SolveResult r;
  for (int i = 0; i < kPoint; ++i) {
    seeder->Solve(chain.path[i], seed.q, r);
    if (r.status == SolveStatus::kConverged) {
      seed.q = r.q;
      ++seed.converged;
    }
    seed.track.push_back(seed.q);
  }
  const VectorX& lower = chain.model.lower_limits();
  const VectorX& upper = chain.model.upper_limits();
  for (int j = 0; j < n; ++j) {
    seed.at_limits += seed.q[j] - lower[j] < 1e-6 || upper[j] - seed.q[j] < 1e-6 ? 1 : 0;
  }
  return seeds[key] = seed;
}

void BM_PathPoint(benchmark::State& state, const std::string& solver_name, int n,
                  bool manipulability) {
  const testing::SyntheticChain& chain = Chain(n);
  const Seed& seed = TrackedSeed(solver_name, n, manipulability);
  std::unique_ptr<IkSolver> solver = CreateSolver(solver_name);
  solver->Setup(chain.model, chain.rcm, Settings(manipulability));
  SolveResult result;
  int converged = 0, runs = 0;
  for (auto _ : state) {
    solver->Solve(chain.path[kPoint], seed.q, result);
    benchmark::DoNotOptimize(result.q.data());
    converged += result.status == SolveStatus::kConverged ? 1 : 0;
    ++runs;
  }
  state.counters["joints"] = n;
  state.counters["converged"] = runs > 0 ? static_cast<double>(converged) / runs : 0.0;
  state.counters["solver_iterations"] = result.iterations;
  state.counters["seeds_converged"] = seed.converged;
  state.counters["seed_joints_at_limits"] = seed.at_limits;
}

void BM_Step(benchmark::State& state, const std::string& solver_name, int n, bool manipulability) {
  const testing::SyntheticChain& chain = Chain(n);
  const Seed& seed = TrackedSeed(solver_name, n, manipulability);
  std::unique_ptr<IkSolver> solver = CreateSolver(solver_name);
  solver->Setup(chain.model, chain.rcm, Settings(manipulability));
  // The first Step of each point 1..kPoint in turn (its seed, its target):
  // repeating one (q, target) would time the QP backend's reuse of an
  // unchanged factorisation instead of a control cycle.
  VectorX qdot(n);
  bool ok = true;
  std::size_t i = 0;
  for (auto _ : state) {
    ok = solver->Step(chain.path[i + 1], seed.track[i], qdot) == StepStatus::kOk && ok;
    benchmark::DoNotOptimize(qdot.data());
    i = i + 1 == seed.track.size() ? 0 : i + 1;
  }
  if (!ok) state.SkipWithError("Step did not return kOk");
  state.counters["joints"] = n;
  state.counters["seeds_converged"] = seed.converged;
  state.counters["seed_joints_at_limits"] = seed.at_limits;
}

void RegisterAll() {
  for (const bool m : {true, false}) {
    const std::string on = m ? "/m_on/" : "/m_off/";
    for (const int n : testing::kSyntheticSizes) {
      for (const char* solver : kStepSolvers) {
        if (!SolverAvailable(solver)) continue;
        benchmark::RegisterBenchmark(
            ("Step/" + std::string(solver) + on + std::to_string(n)).c_str(), BM_Step,
            std::string(solver), n, m)
            ->Unit(benchmark::kMicrosecond);
      }
      for (const char* solver : kPathPointSolvers) {
        if (!SolverAvailable(solver)) continue;  // an optional backend not in this build
        benchmark::RegisterBenchmark(
            ("PathPoint/" + std::string(solver) + on + std::to_string(n)).c_str(), BM_PathPoint,
            std::string(solver), n, m)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace
}  // namespace rcmik

int main(int argc, char** argv) {
  rcmik::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
