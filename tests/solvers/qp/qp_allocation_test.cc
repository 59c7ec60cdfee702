// GoldfarbIdnaniSolver::Solve() must not touch the heap after Setup(n, m).
// Counted with tests/support/allocation_counter.h (operator new and malloc).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "rcmik/solvers/qp/goldfarb_idnani.h"
#include "tests/solvers/qp/qp_test_problems.h"
#include "tests/support/allocation_counter.h"

namespace rcmik::testing {
namespace {

TEST(QpAllocationTest, CounterSeesOperatorNewAndEigenAllocations) {
  {
    AllocationCounter counter;
    auto* p = new std::vector<int>(10);
    delete p;
    EXPECT_GE(counter.Stop(), 1) << "operator new is not counted";
  }
  if (CountsMalloc()) {
    AllocationCounter counter;
    VectorX v = VectorX::Random(64);
    const long count = counter.Stop();
    EXPECT_GE(count, 1) << "Eigen's malloc is not counted (sum " << v.sum() << ")";
  }
}

TEST(QpAllocationTest, SolveDoesNotAllocateAfterSetup) {
  struct Case {
    int n, m;
    std::vector<QpProblem> problems;
  };
  std::mt19937 rng(3);
  std::vector<Case> cases;
  // The benchmark sizes: 24 x 48 dense, and IK shapes with 9 / 11 joints.
  cases.push_back({24, 48, {}});
  for (int k = 0; k < 8; ++k) cases.back().problems.push_back(MakeDenseQp(24, 48, rng));
  cases.push_back({18, 9 + 3 + 6, {}});
  for (int k = 0; k < 8; ++k) cases.back().problems.push_back(MakeIkQp(9, 9, 3, 6, rng));
  cases.push_back({22, 11 + 3 + 6, {}});
  for (int k = 0; k < 8; ++k) cases.back().problems.push_back(MakeIkQp(11, 11, 3, 6, rng));
  // Infeasible, non-positive-definite and iteration-capped solves in the 24 x 48 case.
  QpProblem infeasible = cases[0].problems[0];
  infeasible.lbA(0) = infeasible.ubA(0) = 1e3;
  QpProblem indefinite = cases[0].problems[1];
  indefinite.H(3, 3) = -1.0;
  cases[0].problems.push_back(infeasible);
  cases[0].problems.push_back(indefinite);
  cases[0].problems.push_back(cases[0].problems[2]);  // warm re-solve after failures
  // A control loop with H and A fixed (the factorisation is kept; warm solves
  // reuse the previous active set), the IK shape of the benchmark.
  cases.push_back({24, 48, {MakeIkQp(12, 12, 3, 33, rng)}});
  std::normal_distribution<double> normal(0.0, 1e-3);
  for (int k = 0; k < 8; ++k) {
    QpProblem next = cases.back().problems.back();
    for (int i = 0; i < next.g.size(); ++i) next.g(i) += normal(rng);
    for (int i = 0; i < next.num_constraints(); ++i) {
      const double shift = normal(rng);
      next.lbA(i) += shift;
      next.ubA(i) += shift;
    }
    cases.back().problems.push_back(next);
  }

  for (const Case& c : cases) {
    for (bool warm : {false, true}) {
      GoldfarbIdnaniSolver::Options options;
      options.warm_start = warm;
      GoldfarbIdnaniSolver solver(options);
      solver.Setup(c.n, c.m);
      QpSolution solution;
      solution.Resize(c.n, c.m);
      int optimal = 0;
      AllocationCounter counter;
      for (const QpProblem& qp : c.problems) {
        optimal += solver.Solve(qp, solution) == QpStatus::kOptimal;
      }
      const long count = counter.Stop();
      EXPECT_EQ(count, 0) << "n = " << c.n << ", m = " << c.m << ", warm " << warm;
      EXPECT_GE(optimal, 8) << "the problems must be mostly solvable";
    }
  }
  // The iteration cap path.
  GoldfarbIdnaniSolver::Options capped;
  capped.max_iterations = 3;
  GoldfarbIdnaniSolver solver(capped);
  solver.Setup(24, 48);
  QpSolution solution;
  solution.Resize(24, 48);
  AllocationCounter counter;
  const QpStatus status = solver.Solve(cases[0].problems[0], solution);
  EXPECT_EQ(counter.Stop(), 0);
  EXPECT_EQ(status, QpStatus::kMaxIterations);
}

}  // namespace
}  // namespace rcmik::testing
