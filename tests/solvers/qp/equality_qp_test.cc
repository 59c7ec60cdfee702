// The equality-only shortcut (rcmik/solvers/qp/equality_qp.h) against the
// Goldfarb-Idnani solver on the conformance families: where it claims the
// optimum, the KKT conditions hold and x is the dual method's; where the
// optimum has an active inequality, or the problem is infeasible, it declines.
#include "rcmik/solvers/qp/equality_qp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "qp_kkt.h"
#include "qp_test_problems.h"
#include "rcmik/solvers/qp/goldfarb_idnani.h"

namespace rcmik {
namespace {

using testing::IsFeasibleFamily;
using testing::kAllQpFamilies;
using testing::MakeTestQp;
using testing::SatisfiesKkt;

// An inequality side carries a multiplier above this (relative to the
// gradient's scale) at the optimum: the shortcut's point cannot be it.
constexpr double kActiveMultiplier = 1e-6;

bool HasActiveInequality(const QpProblem& p, const QpSolution& s) {
  const double scale = 1.0 + p.g.lpNorm<Eigen::Infinity>() + p.H.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < p.num_variables(); ++i) {
    if (std::abs(s.bound_multipliers[i]) > kActiveMultiplier * scale) return true;
  }
  for (int i = 0; i < p.num_constraints(); ++i) {
    if (p.lbA[i] != p.ubA[i] && std::abs(s.constraint_multipliers[i]) > kActiveMultiplier * scale)
      return true;
  }
  return false;
}

TEST(EqualityQpShortcut, AgreesWithTheDualMethodOrDeclines) {
  int claimed = 0, declined_active = 0;
  for (const auto family : kAllQpFamilies) {
    for (unsigned seed = 0; seed < 40; ++seed) {
      const testing::TestQp test = MakeTestQp(family, seed, 30);
      const QpProblem& p = test.problem;
      GoldfarbIdnaniSolver gi;
      QpSolution reference;
      const QpStatus status = gi.Solve(p, reference);
      EqualityQpShortcut shortcut;
      QpSolution solution;
      const bool ok = shortcut.Solve(p, solution);
      if (!IsFeasibleFamily(family) || status == QpStatus::kInfeasible) {
        EXPECT_FALSE(ok) << "claimed an optimum of an infeasible problem: " << test.description;
        continue;
      }
      ASSERT_EQ(status, QpStatus::kOptimal) << test.description;
      if (HasActiveInequality(p, reference)) {
        EXPECT_FALSE(ok) << "claimed an optimum where an inequality is active: "
                         << test.description;
        declined_active += ok ? 0 : 1;
        continue;
      }
      if (!ok) continue;  // declining is always allowed (dependence, fixed bounds, ...)
      ++claimed;
      EXPECT_EQ(solution.status, QpStatus::kOptimal);
      EXPECT_TRUE(SatisfiesKkt(p, solution, testing::KktTolerances{}, test.description));
      const double scale = 1.0 + reference.x.lpNorm<Eigen::Infinity>();
      EXPECT_LE((solution.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-7 * scale)
          << test.description;
      EXPECT_NEAR(solution.objective, reference.objective,
                  1e-7 * (1.0 + std::abs(reference.objective)))
          << test.description;
    }
  }
  // Not vacuous: both branches are taken on these families.
  EXPECT_GE(claimed, 40);
  EXPECT_GE(declined_active, 40);
}

// Equality rows only, no bounds: the shortcut is the KKT solution itself.
TEST(EqualityQpShortcut, SolvesEveryEqualityOnlyProblem) {
  for (unsigned seed = 0; seed < 40; ++seed) {
    const testing::TestQp test = MakeTestQp(testing::QpFamily::kEqualityOnly, seed, 30);
    EqualityQpShortcut shortcut;
    QpSolution solution;
    ASSERT_TRUE(shortcut.Solve(test.problem, solution)) << test.description;
    EXPECT_TRUE(SatisfiesKkt(test.problem, solution, testing::KktTolerances{}, test.description));
  }
}

QpProblem SmallProblem() {
  QpProblem p(3, 2);
  p.H << 2.0, 0.5, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 3.0;
  p.g << -1.0, 0.5, 0.25;
  p.A << 1.0, 1.0, 0.0, 0.0, 1.0, -1.0;
  p.lbA << 0.3, -kQpInfinity;
  p.ubA << 0.3, kQpInfinity;
  return p;
}

TEST(EqualityQpShortcut, DeclinesWhereItCannotBeSure) {
  EqualityQpShortcut shortcut;
  QpSolution solution;
  QpProblem p = SmallProblem();
  ASSERT_TRUE(shortcut.Solve(p, solution));
  const VectorX x = solution.x;

  QpProblem bound = p;  // the unconstrained-side optimum violates a bound
  bound.ub[0] = x[0] - 0.1;
  EXPECT_FALSE(shortcut.Solve(bound, solution));

  QpProblem row = p;  // ... or an inequality row
  row.lbA[1] = row.A.row(1).dot(x) + 0.1;
  EXPECT_FALSE(shortcut.Solve(row, solution));

  QpProblem fixed = p;  // an equality bound is left to the full solver
  fixed.lb[2] = fixed.ub[2] = 0.0;
  EXPECT_FALSE(shortcut.Solve(fixed, solution));

  QpProblem dependent(3, 2);  // two equal equality rows
  dependent.H = p.H;
  dependent.g = p.g;
  dependent.A << 1.0, 1.0, 0.0, 1.0, 1.0, 0.0;
  dependent.lbA << 0.3, 0.3;
  dependent.ubA << 0.3, 0.3;
  EXPECT_FALSE(shortcut.Solve(dependent, solution));

  QpProblem indefinite = p;  // H not positive definite
  indefinite.H(2, 2) = -1.0;
  EXPECT_FALSE(shortcut.Solve(indefinite, solution));
}

}  // namespace
}  // namespace rcmik
