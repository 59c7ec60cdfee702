// GoldfarbIdnaniSolver::Solve() must not touch the heap after Setup(n, m).
// This binary replaces the global operator new family and, on glibc, also
// interposes malloc/calloc/realloc/memalign (Eigen allocates with malloc, not
// with operator new), and counts every call while counting is switched on.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "solvers/qp/goldfarb_idnani.h"
#include "tests/solvers/qp/qp_test_problems.h"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void Count() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}

// Counts allocations made between construction and Stop().
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  long Stop() {
    g_counting = false;
    return g_allocations.load();
  }
  ~AllocationCounter() { g_counting = false; }
};

}  // namespace

// The replaced operator new allocates with malloc, so free() is the match.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  Count();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  Count();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  Count();
  const std::size_t a = static_cast<std::size_t>(alignment);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define RCMIK_COUNTS_MALLOC 1
// glibc exports its allocator under these names; the executable's malloc
// interposes the library one for every caller outside libc.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  Count();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
}
#else
#define RCMIK_COUNTS_MALLOC 0
#endif

namespace rcmik::testing {
namespace {

TEST(QpAllocationTest, CounterSeesOperatorNewAndEigenAllocations) {
  {
    AllocationCounter counter;
    auto* p = new std::vector<int>(10);
    delete p;
    EXPECT_GE(counter.Stop(), 1) << "operator new is not counted";
  }
  if (RCMIK_COUNTS_MALLOC) {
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
