// QP backends on the problem sizes the IK solvers produce: IK shapes with 9
// and 11 joints plus as many task slacks (18 / 22 variables, velocity box,
// 3 RCM equalities, 6 limit rows), an IK shape with 24 variables / 48 rows
// (12 joints + 12 slacks, 3 RCM equalities, 33 limit rows), and a dense
// random 24-variable / 48-row problem (12 equalities, 36 two- or one-sided
// rows, box on every variable; about 23 sides active at the optimum, so
// close to a vertex: the hard case for an active-set method).
// Cold: every solve starts from scratch on a different random problem.
// Warm: a control-loop sequence (each problem a small perturbation of g and
// the row bounds of the previous one) solved with the previous active set;
// H and A are unchanged, so the solver keeps its factorisation.
// WarmMoving: the same with H and A drifting too (as when the Jacobian moves
// every cycle), so the factorisation is rebuilt on every solve.
// Counters (Goldfarb-Idnani): qp_iterations (dual steps, equalities
// included), active_set_changes (inequality additions and drops),
// equality_steps, reused (share of solves that kept the factorisation).
//
//   build-qp/bin/qp_benchmark --benchmark_format=json --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "rcmik/solvers/qp/goldfarb_idnani.h"
#include "tests/solvers/qp/qp_test_problems.h"
#include "tests/support/ipopt_qp_solver.h"

namespace rcmik {
namespace {

// Problems per pool (cycled through by the benchmark loop).
constexpr int kPoolSize = 64;

enum Shape { kIk9 = 0, kIk11 = 1, kIk24x48 = 2, kDense24x48 = 3 };

QpProblem MakeProblem(Shape shape, std::mt19937& rng) {
  switch (shape) {
    case kIk9:
      return testing::MakeIkQp(9, 9, 3, 6, rng);
    case kIk11:
      return testing::MakeIkQp(11, 11, 3, 6, rng);
    case kIk24x48:
      return testing::MakeIkQp(12, 12, 3, 33, rng);
    case kDense24x48:
      break;
  }
  return testing::MakeDenseQp(24, 48, rng);
}

// Independent random problems.
std::vector<QpProblem> IndependentPool(Shape shape) {
  std::mt19937 rng(1234 + shape);
  std::vector<QpProblem> pool;
  for (int k = 0; k < kPoolSize; ++k) pool.push_back(MakeProblem(shape, rng));
  return pool;
}

// A random walk: g and the row bounds drift by ~1e-3 per step.
// With moving_matrices, H <- (I + B)^T H (I + B) (B ~ 1e-3 on the pattern of
// H, so H stays positive definite and keeps its blocks) and each nonzero of
// A moves by ~1e-3 relative.
std::vector<QpProblem> ControlLoopPool(Shape shape, bool moving_matrices = false) {
  std::mt19937 rng(4321 + shape);
  std::normal_distribution<double> normal(0.0, 1e-3);
  std::vector<QpProblem> pool{MakeProblem(shape, rng)};
  for (int k = 1; k < kPoolSize; ++k) {
    QpProblem next = pool.back();
    for (int i = 0; i < next.g.size(); ++i) next.g(i) += normal(rng) * (1 + std::abs(next.g(i)));
    for (int i = 0; i < next.num_constraints(); ++i) {
      const double shift = normal(rng);
      if (std::isfinite(next.lbA(i))) next.lbA(i) += shift;
      if (std::isfinite(next.ubA(i))) next.ubA(i) += shift;
    }
    if (moving_matrices) {
      const int n = next.num_variables();
      MatrixX B = MatrixX::Identity(n, n);
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) B(i, j) += next.H(i, j) != 0.0 ? normal(rng) : 0.0;
      }
      next.H = (B.transpose() * next.H * B).eval();
      next.H = (0.5 * (next.H + next.H.transpose())).eval();
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < next.num_constraints(); ++i) next.A(i, j) *= 1.0 + normal(rng);
      }
    }
    pool.push_back(next);
  }
  return pool;
}

void Run(benchmark::State& state, QpSolver& solver, const std::vector<QpProblem>& pool,
         const GoldfarbIdnaniSolver* statistics = nullptr) {
  const int n = pool.front().num_variables();
  const int m = pool.front().num_constraints();
  solver.Setup(n, m);
  QpSolution solution;
  solution.Resize(n, m);
  std::size_t k = 0;
  long iterations = 0;
  long failures = 0;
  long changes = 0;
  long equality_steps = 0;
  long reused = 0;
  for (auto _ : state) {
    solver.Solve(pool[k], solution);
    benchmark::DoNotOptimize(solution.x.data());
    iterations += solution.iterations;
    failures += solution.status != QpStatus::kOptimal;
    if (statistics != nullptr) {
      changes += statistics->statistics().active_set_changes();
      equality_steps += statistics->statistics().equality_steps;
      reused += statistics->statistics().reused_active_set;
    }
    k = (k + 1) % pool.size();
  }
  auto average = [](long count) {
    return benchmark::Counter(static_cast<double>(count), benchmark::Counter::kAvgIterations);
  };
  state.counters["qp_iterations"] = average(iterations);
  if (statistics != nullptr) {
    state.counters["active_set_changes"] = average(changes);
    state.counters["equality_steps"] = average(equality_steps);
    state.counters["reused"] = average(reused);
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["n"] = n;
  state.counters["m"] = m;
}

void BM_GoldfarbIdnaniCold(benchmark::State& state) {
  GoldfarbIdnaniSolver::Options options;
  options.warm_start = false;
  GoldfarbIdnaniSolver solver(options);
  Run(state, solver, IndependentPool(static_cast<Shape>(state.range(0))), &solver);
}

void BM_GoldfarbIdnaniWarm(benchmark::State& state) {
  GoldfarbIdnaniSolver solver;
  Run(state, solver, ControlLoopPool(static_cast<Shape>(state.range(0))), &solver);
}

void BM_GoldfarbIdnaniWarmMoving(benchmark::State& state) {
  GoldfarbIdnaniSolver solver;
  Run(state, solver, ControlLoopPool(static_cast<Shape>(state.range(0)), true), &solver);
}

void BM_IpoptCold(benchmark::State& state) {
  IpoptQpSolver solver;
  Run(state, solver, IndependentPool(static_cast<Shape>(state.range(0))));
}

// The reference has no warm start; it runs on the control-loop sequence for
// a like-for-like comparison with BM_GoldfarbIdnaniWarm.
void BM_IpoptControlLoop(benchmark::State& state) {
  IpoptQpSolver solver;
  Run(state, solver, ControlLoopPool(static_cast<Shape>(state.range(0))));
}

void Shapes(benchmark::internal::Benchmark* b) {
  // 0: IK 9 joints (18 x 18), 1: IK 11 joints (22 x 20), 2: IK 24 x 48, 3: dense 24 x 48.
  b->ArgName("shape");
  b->Arg(kIk9)->Arg(kIk11)->Arg(kIk24x48)->Arg(kDense24x48);
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_GoldfarbIdnaniCold)->Apply(Shapes);
BENCHMARK(BM_GoldfarbIdnaniWarm)->Apply(Shapes);
BENCHMARK(BM_GoldfarbIdnaniWarmMoving)->Apply(Shapes);
BENCHMARK(BM_IpoptCold)->Apply(Shapes);
BENCHMARK(BM_IpoptControlLoop)->Apply(Shapes);

}  // namespace
}  // namespace rcmik

BENCHMARK_MAIN();
