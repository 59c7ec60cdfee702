// Targeted tests of the in-house Goldfarb-Idnani QP solver and of
// QpProblem::Validate(): closed-form problems, input errors, statuses and the
// warm start.
#include "rcmik/solvers/qp/goldfarb_idnani.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <string>

#include "tests/solvers/qp/qp_kkt.h"
#include "tests/solvers/qp/qp_test_problems.h"
#include "tests/support/ipopt_qp_solver.h"

namespace rcmik::testing {
namespace {

using ::testing::HasSubstr;

// Closed-form answers are reproduced to rounding.
constexpr double kExactTolerance = 1e-12;
// Warm and cold solves of the same problem agree to rounding (relative).
constexpr double kWarmColdTolerance = 1e-9;
constexpr KktTolerances kKkt{1e-10, 1e-10, 1e-10, 1e-10};

QpProblem RandomUnconstrained(int n, unsigned seed) {
  std::mt19937 rng(seed);
  QpProblem qp(n, 0);
  qp.H = RandomSpd(n, 100.0, rng);
  std::normal_distribution<double> normal;
  for (int i = 0; i < n; ++i) qp.g(i) = normal(rng);
  return qp;
}

TEST(GoldfarbIdnaniTest, UnconstrainedIsNewtonStep) {
  const QpProblem qp = RandomUnconstrained(12, 1);
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
  const VectorX expected = -qp.H.llt().solve(qp.g);
  EXPECT_LE((solution.x - expected).norm(), kExactTolerance * (1 + expected.norm()))
      << "got " << solution.x.transpose() << "\nwant " << expected.transpose();
  EXPECT_EQ(solution.iterations, 0);
  EXPECT_EQ(solver.num_active(), 0);
  EXPECT_NEAR(solution.objective, 0.5 * qp.g.dot(expected), kExactTolerance);
  EXPECT_EQ(solution.bound_multipliers.cwiseAbs().maxCoeff(), 0.0);
}

TEST(GoldfarbIdnaniTest, InactiveBoundsDoNotChangeTheUnconstrainedSolution) {
  QpProblem qp = RandomUnconstrained(8, 2);
  const VectorX expected = -qp.H.llt().solve(qp.g);
  qp.lb = expected.array() - 1.0;
  qp.ub = expected.array() + 1.0;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
  EXPECT_LE((solution.x - expected).norm(), kExactTolerance * (1 + expected.norm()));
  EXPECT_EQ(solver.num_active(), 0);
}

TEST(GoldfarbIdnaniTest, SingleEqualityIsAProjection) {
  // min 1/2 ||x||^2 s.t. a^T x = b:  x = a b / ||a||^2, y = -b / ||a||^2.
  QpProblem qp(4, 1);
  const VectorX a = (VectorX(4) << 1.0, -2.0, 0.5, 3.0).finished();
  const double b = 2.5;
  qp.A.row(0) = a.transpose();
  qp.lbA(0) = qp.ubA(0) = b;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
  const VectorX expected = a * b / a.squaredNorm();
  EXPECT_LE((solution.x - expected).norm(), kExactTolerance)
      << "got " << solution.x.transpose() << "\nwant " << expected.transpose();
  EXPECT_NEAR(solution.constraint_multipliers(0), -b / a.squaredNorm(), kExactTolerance);
  EXPECT_TRUE(SatisfiesKkt(qp, solution, kKkt, "single equality"));
}

TEST(GoldfarbIdnaniTest, TextbookInequalityExample) {
  // Nocedal & Wright, Example 16.4: min (x1 - 1)^2 + (x2 - 2.5)^2 subject to
  // x1 - 2 x2 >= -2, -x1 - 2 x2 >= -6, -x1 + 2 x2 >= -2, x >= 0.
  // Solution (1.4, 1.7), first row active with multiplier 0.8 (lower side).
  QpProblem qp(2, 3);
  qp.H = 2.0 * MatrixX::Identity(2, 2);
  qp.g << -2.0, -5.0;
  qp.A << 1, -2, -1, -2, -1, 2;
  qp.lbA << -2, -6, -2;
  qp.lb.setZero();
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
  EXPECT_NEAR(solution.x(0), 1.4, kExactTolerance);
  EXPECT_NEAR(solution.x(1), 1.7, kExactTolerance);
  EXPECT_NEAR(solution.constraint_multipliers(0), -0.8, kExactTolerance);
  EXPECT_EQ(solution.constraint_multipliers(1), 0.0);
  EXPECT_EQ(solution.constraint_multipliers(2), 0.0);
  // f = (x1 - 1)^2 + (x2 - 2.5)^2 - 7.25 (the QP form drops the constant).
  EXPECT_NEAR(solution.objective, 0.4 * 0.4 + 0.8 * 0.8 - 7.25, kExactTolerance);
}

TEST(GoldfarbIdnaniTest, UpperSidesHavePositiveMultipliers) {
  // min 1/2 ||x - c||^2 with c above the box and above a row's upper side.
  QpProblem qp(2, 1);
  qp.g << -3.0, -3.0;
  qp.ub << 1.0, kQpInfinity;
  qp.A << 0.0, 1.0;
  qp.ubA << 2.0;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
  EXPECT_NEAR(solution.x(0), 1.0, kExactTolerance);
  EXPECT_NEAR(solution.x(1), 2.0, kExactTolerance);
  EXPECT_NEAR(solution.bound_multipliers(0), 2.0, kExactTolerance);
  EXPECT_NEAR(solution.constraint_multipliers(0), 1.0, kExactTolerance);
}

TEST(GoldfarbIdnaniTest, FixedVariablesAreEqualities) {
  QpProblem qp = RandomUnconstrained(5, 3);
  qp.lb(1) = qp.ub(1) = 0.25;
  qp.lb(3) = qp.ub(3) = -2.0;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
  EXPECT_EQ(solution.x(1), 0.25);
  EXPECT_EQ(solution.x(3), -2.0);
  EXPECT_TRUE(SatisfiesKkt(qp, solution, kKkt, "fixed variables"));
}

TEST(GoldfarbIdnaniTest, DuplicatedEqualityIsRedundant) {
  QpProblem qp(3, 3);
  qp.A << 1, 1, 1, 2, 2, 2, 1, -1, 0;
  qp.lbA << 1, 2, 0.5;
  qp.ubA = qp.lbA;
  qp.g << 1, 2, 3;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
  EXPECT_TRUE(SatisfiesKkt(qp, solution, kKkt, "duplicated equality"));
  EXPECT_EQ(solver.num_active(), 2) << "the copy must not enter the active set";
}

TEST(GoldfarbIdnaniTest, InconsistentEqualitiesAreInfeasibleWithCertificate) {
  QpProblem qp(3, 2);
  qp.A << 1, 1, 1, 2, 2, 2;
  qp.lbA << 1, 3;
  qp.ubA = qp.lbA;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  EXPECT_EQ(solver.Solve(qp, solution), QpStatus::kInfeasible);
  EXPECT_THAT(std::string(solver.last_message()), HasSubstr("infeasible"));
  EXPECT_TRUE(IsInfeasibilityCertificate(qp, solution, 1e-12, 1e-8, "x1+x2+x3 = 1 and = 1.5"));
}

TEST(GoldfarbIdnaniTest, ZeroRows) {
  QpProblem qp(2, 2);
  qp.lbA << -1.0, 0.5;  // row 0 admits 0, row 1 does not
  qp.ubA << 1.0, 2.0;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  EXPECT_EQ(solver.Solve(qp, solution), QpStatus::kInfeasible);
  EXPECT_TRUE(IsInfeasibilityCertificate(qp, solution, 1e-12, 1e-8, "zero row"));
  qp.lbA(1) = -0.5;
  EXPECT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
}

TEST(GoldfarbIdnaniTest, BoxAgainstRowIsInfeasibleWithCertificate) {
  QpProblem qp(3, 1);
  qp.lb.setConstant(-1.0);
  qp.ub.setConstant(1.0);
  qp.A << 1, 1, 1;
  qp.lbA << 3.5;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  EXPECT_EQ(solver.Solve(qp, solution), QpStatus::kInfeasible);
  EXPECT_TRUE(IsInfeasibilityCertificate(qp, solution, 1e-12, 1e-8, "sum(x) >= 3.5 on [-1,1]^3"));
}

TEST(GoldfarbIdnaniTest, NotPositiveDefiniteHessianIsANumericalError) {
  QpProblem qp(3, 0);
  qp.H.diagonal() << 1.0, -1.0, 2.0;
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  EXPECT_EQ(solver.Solve(qp, solution), QpStatus::kNumericalError);
  EXPECT_THAT(std::string(solver.last_message()), HasSubstr("not positive definite"));
  qp.H.diagonal() << 1.0, 0.0, 2.0;  // semidefinite
  EXPECT_EQ(solver.Solve(qp, solution), QpStatus::kNumericalError);
  EXPECT_THAT(std::string(solver.last_message()), HasSubstr("not positive definite"));
  qp.H.diagonal() << 1.0, 1.0, 2.0;
  EXPECT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << solver.last_message();
}

TEST(GoldfarbIdnaniTest, NonFiniteInputIsANumericalError) {
  QpProblem qp(2, 1);
  qp.g(1) = std::nan("");
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  EXPECT_EQ(solver.Solve(qp, solution), QpStatus::kNumericalError);
  EXPECT_THAT(std::string(solver.last_message()), HasSubstr("non-finite"));
}

TEST(GoldfarbIdnaniTest, IterationCapIsReported) {
  std::mt19937 rng(7);
  const QpProblem qp = MakeDenseQp(24, 48, rng);
  GoldfarbIdnaniSolver::Options options;
  options.max_iterations = 2;
  GoldfarbIdnaniSolver capped(options);
  GoldfarbIdnaniSolver free_running;
  QpSolution solution;
  ASSERT_EQ(free_running.Solve(qp, solution), QpStatus::kOptimal);
  ASSERT_GT(solution.iterations, 2) << "the test needs a problem with more active sides";
  EXPECT_EQ(capped.Solve(qp, solution), QpStatus::kMaxIterations);
  EXPECT_EQ(solution.iterations, 2);
  EXPECT_THAT(std::string(capped.last_message()), HasSubstr("iteration limit"));
}

TEST(GoldfarbIdnaniTest, CrossedBoundsAreRejectedByValidateAndSolve) {
  QpProblem qp(3, 1);
  qp.lb << 0.0, 1.0, 0.0;
  qp.ub << 1.0, 0.5, 1.0;
  EXPECT_THAT(qp.Validate(), HasSubstr("lb(1) = 1 > ub(1) = 0.5"));
  GoldfarbIdnaniSolver in_house;
  IpoptQpSolver reference;
  QpSolution solution;
  EXPECT_EQ(in_house.Solve(qp, solution), QpStatus::kInfeasible);
  EXPECT_THAT(std::string(in_house.last_message()), HasSubstr("lb > ub"));
  EXPECT_EQ(reference.Solve(qp, solution), QpStatus::kInfeasible);
  qp.ub(1) = 2.0;
  qp.lbA(0) = 1.0;
  qp.ubA(0) = -1.0;
  EXPECT_THAT(qp.Validate(), HasSubstr("lbA(0) = 1 > ubA(0) = -1"));
  EXPECT_EQ(in_house.Solve(qp, solution), QpStatus::kInfeasible);
}

TEST(QpProblemTest, ValidateNamesTheField) {
  QpProblem qp(3, 2);
  EXPECT_EQ(qp.Validate(), "");
  QpProblem bad = qp;
  bad.A.resize(2, 4);
  EXPECT_THAT(bad.Validate(), HasSubstr("A is 2 x 4, expected 2 x 3"));
  bad = qp;
  bad.lbA.resize(3);
  EXPECT_THAT(bad.Validate(), HasSubstr("lbA is 3 x 1, expected 2 x 1"));
  bad = qp;
  bad.H(0, 1) = std::nan("");
  EXPECT_THAT(bad.Validate(), HasSubstr("H(0, 1) = nan is not finite"));
  bad = qp;
  bad.H(0, 2) = 0.5;
  EXPECT_THAT(bad.Validate(), HasSubstr("H is not symmetric"));
  bad = qp;
  bad.A(1, 2) = kQpInfinity;
  EXPECT_THAT(bad.Validate(), HasSubstr("A(1, 2) = inf is not finite"));
  bad = qp;
  bad.lb(2) = kQpInfinity;
  EXPECT_THAT(bad.Validate(), HasSubstr("lb(2) = +inf"));
  bad = qp;
  bad.ubA(0) = std::nan("");
  EXPECT_THAT(bad.Validate(), HasSubstr("is NaN"));
  EXPECT_THAT(QpProblem(0, 0).Validate(), HasSubstr("at least one variable"));
}

TEST(QpProblemTest, StatusNames) {
  EXPECT_EQ(ToString(QpStatus::kOptimal), "optimal");
  EXPECT_EQ(ToString(QpStatus::kInfeasible), "infeasible");
  EXPECT_EQ(ToString(QpStatus::kMaxIterations), "max_iterations");
  EXPECT_EQ(ToString(QpStatus::kNumericalError), "numerical_error");
}

// A slightly perturbed problem (control-loop step): perturb g, the row
// bounds and the box by ~1e-3 relative.
QpProblem Perturbed(const QpProblem& qp, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1e-3);
  QpProblem next = qp;
  for (int i = 0; i < next.g.size(); ++i) next.g(i) += normal(rng) * (1 + std::abs(qp.g(i)));
  for (int i = 0; i < next.num_constraints(); ++i) {
    const double shift = normal(rng);
    if (std::isfinite(next.lbA(i))) next.lbA(i) += shift;
    if (std::isfinite(next.ubA(i))) next.ubA(i) += shift;
  }
  return next;
}

TEST(GoldfarbIdnaniTest, WarmStartGivesTheSameAnswerInFewerIterations) {
  std::mt19937 rng(11);
  int total_warm = 0;
  int total_cold = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const QpProblem first = trial % 2 == 0 ? MakeDenseQp(24, 48, rng) : MakeIkQp(11, 11, 3, 6, rng);
    const QpProblem second = Perturbed(first, rng);
    // Half the trials rebuild the factorisation (the warm start proper), half
    // keep the previous one (H and A are unchanged here).
    GoldfarbIdnaniSolver::Options warm_options;
    warm_options.reuse_factorization = trial % 4 < 2;
    GoldfarbIdnaniSolver warm(warm_options);
    GoldfarbIdnaniSolver::Options cold_options;
    cold_options.warm_start = false;
    GoldfarbIdnaniSolver cold(cold_options);
    QpSolution warm_solution;
    QpSolution cold_solution;
    ASSERT_EQ(warm.Solve(first, warm_solution), QpStatus::kOptimal);
    ASSERT_EQ(warm.Solve(second, warm_solution), QpStatus::kOptimal) << warm.last_message();
    ASSERT_EQ(cold.Solve(second, cold_solution), QpStatus::kOptimal) << cold.last_message();
    const double distance = (warm_solution.x - cold_solution.x).cwiseAbs().maxCoeff() /
                            (1 + cold_solution.x.cwiseAbs().maxCoeff());
    EXPECT_LE(distance, kWarmColdTolerance)
        << "trial " << trial << "\nwarm: " << Describe(warm_solution)
        << "\ncold: " << Describe(cold_solution);
    EXPECT_TRUE(SatisfiesKkt(second, warm_solution, kKkt, "warm start"));
    EXPECT_LT(warm_solution.iterations, cold_solution.iterations)
        << "trial " << trial << ": " << cold.num_active() << " active sides";
    EXPECT_EQ(warm.statistics().reused_active_set, warm_options.reuse_factorization);
    EXPECT_LT(warm.statistics().active_set_changes(), cold.statistics().active_set_changes())
        << "trial " << trial;
    total_warm += warm_solution.iterations;
    total_cold += cold_solution.iterations;
  }
  RecordProperty("warm_iterations", total_warm);
  RecordProperty("cold_iterations", total_cold);
}

TEST(GoldfarbIdnaniTest, WarmStartSurvivesSizeChangesAndInfeasibleSolves) {
  std::mt19937 rng(5);
  GoldfarbIdnaniSolver solver;
  GoldfarbIdnaniSolver::Options cold_options;
  cold_options.warm_start = false;
  GoldfarbIdnaniSolver cold(cold_options);
  const QpProblem small = MakeDenseQp(10, 12, rng);
  const QpProblem large = MakeDenseQp(24, 48, rng);
  QpProblem infeasible_copy = large;
  infeasible_copy.lbA(0) = infeasible_copy.ubA(0) = 1e3;  // outside the box's reach
  const QpProblem& infeasible = infeasible_copy;
  for (const QpProblem* qp : {&small, &large, &infeasible, &large, &small, &small}) {
    QpSolution a;
    QpSolution b;
    const QpStatus status = solver.Solve(*qp, a);
    ASSERT_EQ(status, cold.Solve(*qp, b)) << solver.last_message();
    if (status != QpStatus::kOptimal) continue;
    EXPECT_LE((a.x - b.x).cwiseAbs().maxCoeff(), kWarmColdTolerance * (1 + b.x.norm()));
  }
}

TEST(GoldfarbIdnaniTest, WarmStartFromUnrelatedProblemIsStillCorrect) {
  std::mt19937 rng(9);
  GoldfarbIdnaniSolver solver;
  for (int k = 0; k < 50; ++k) {
    const QpProblem qp = MakeDenseQp(18, 20, rng);
    QpSolution solution;
    ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << "problem " << k;
    EXPECT_TRUE(SatisfiesKkt(qp, solution, kKkt, "problem " + std::to_string(k)));
  }
}

// Relative distance of x to a cold solve's x.
double DistanceToCold(const QpProblem& qp, const QpSolution& solution) {
  GoldfarbIdnaniSolver::Options options;
  options.warm_start = false;
  GoldfarbIdnaniSolver cold(options);
  QpSolution reference;
  if (cold.Solve(qp, reference) != QpStatus::kOptimal) return kQpInfinity;
  return (solution.x - reference.x).cwiseAbs().maxCoeff() / (1 + reference.x.cwiseAbs().maxCoeff());
}

// A control loop with H and A fixed: every solve after the first keeps the
// previous factorisation (but every kMaxFactorizationReuses + 1-th, which
// rebuilds it), stays exact over a long sequence (no drift) and changes few
// active sides.
TEST(GoldfarbIdnaniTest, ReusedFactorizationStaysExactOverALongSequence) {
  std::mt19937 rng(21);
  for (const bool ik : {true, false}) {
    QpProblem qp = ik ? MakeIkQp(12, 12, 3, 33, rng) : MakeDenseQp(24, 48, rng);
    const int num_equalities = static_cast<int>((qp.lbA.array() == qp.ubA.array()).count());
    GoldfarbIdnaniSolver solver;
    QpSolution solution;
    int reused = 0;
    long changes = 0;
    constexpr int kSolves = 300;
    for (int k = 0; k < kSolves; ++k) {
      qp = Perturbed(qp, rng);
      ASSERT_EQ(solver.Solve(qp, solution), QpStatus::kOptimal) << "solve " << k;
      ASSERT_TRUE(SatisfiesKkt(qp, solution, kKkt, "solve " + std::to_string(k)));
      ASSERT_LE(DistanceToCold(qp, solution), kWarmColdTolerance) << "solve " << k;
      reused += solver.statistics().reused_active_set;
      if (k > 0) changes += solver.statistics().active_set_changes();
      EXPECT_EQ(solver.statistics().reused_hessian, k > 0);
      EXPECT_EQ(solver.statistics().equality_steps,
                solver.statistics().reused_active_set ? 0 : num_equalities)
          << "solve " << k;
    }
    const int rebuilds = (kSolves - 1) / (GoldfarbIdnaniSolver::kMaxFactorizationReuses + 1);
    EXPECT_EQ(reused, kSolves - 1 - rebuilds) << (ik ? "IK" : "dense");
    // A 1e-3 drift moves the optimum a little: on average at most two sides.
    EXPECT_LE(static_cast<double>(changes) / (kSolves - 1), 2.0) << (ik ? "IK" : "dense");
  }
}

// H <- (I + B)^T H (I + B) with B ~ scale on the pattern of H (stays
// positive definite, keeps its blocks), each entry of A scaled by 1 + ~scale,
// g and the row bounds perturbed as in Perturbed: the IK solvers' case.
QpProblem Drifted(const QpProblem& qp, double scale, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, scale);
  QpProblem next = qp;
  for (int i = 0; i < next.g.size(); ++i) next.g(i) += normal(rng) * (1 + std::abs(qp.g(i)));
  for (int i = 0; i < next.num_constraints(); ++i) {
    const double shift = normal(rng);
    if (std::isfinite(next.lbA(i))) next.lbA(i) += shift;
    if (std::isfinite(next.ubA(i))) next.ubA(i) += shift;
  }
  const int n = next.num_variables();
  MatrixX B = MatrixX::Identity(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) B(i, j) += qp.H(i, j) != 0.0 ? normal(rng) : 0.0;
  }
  next.H = (B.transpose() * qp.H * B).eval();
  next.H = (0.5 * (next.H + next.H.transpose())).eval();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < next.num_constraints(); ++i) next.A(i, j) *= 1.0 + normal(rng);
  }
  return next;
}

// The warm start with H and A moving every solve (nothing reused but the
// active set) matches a cold solve at every step, for small drifts (the
// active set barely changes) and larger ones (it changes often).
TEST(GoldfarbIdnaniTest, WarmStartWithMovingHAndAMatchesColdOverALongSequence) {
  std::mt19937 rng(31);
  for (const double scale : {1e-3, 1e-2}) {
    for (const bool ik : {true, false}) {
      QpProblem qp = ik ? MakeIkQp(12, 12, 3, 33, rng) : MakeDenseQp(24, 48, rng);
      const int num_equalities = static_cast<int>((qp.lbA.array() == qp.ubA.array()).count());
      const std::string name = std::string(ik ? "IK" : "dense") + " drift " + std::to_string(scale);
      GoldfarbIdnaniSolver solver;
      GoldfarbIdnaniSolver::Options cold_options;
      cold_options.warm_start = false;
      GoldfarbIdnaniSolver cold(cold_options);
      QpSolution solution;
      QpSolution reference;
      long warm_changes = 0;
      long cold_changes = 0;
      int num_warm = 0;
      constexpr int kSolves = 300;
      int restarts = 0;
      bool previous_optimal = false;  // the solve is a warm start
      for (int k = 0; k < kSolves; ++k) {
        qp = Drifted(qp, scale, rng);
        const QpStatus status = solver.Solve(qp, solution);
        ASSERT_EQ(status, cold.Solve(qp, reference)) << name << " solve " << k;
        if (status != QpStatus::kOptimal) {
          // The random walk of the bounds made the rows infeasible (both
          // solvers agree): the walk restarts from a new problem.
          ASSERT_EQ(status, QpStatus::kInfeasible) << name << " solve " << k;
          qp = ik ? MakeIkQp(12, 12, 3, 33, rng) : MakeDenseQp(24, 48, rng);
          ++restarts;
          previous_optimal = false;
          continue;
        }
        ASSERT_TRUE(SatisfiesKkt(qp, solution, kKkt, name + " solve " + std::to_string(k)));
        const double distance = (solution.x - reference.x).cwiseAbs().maxCoeff() /
                                (1 + reference.x.cwiseAbs().maxCoeff());
        ASSERT_LE(distance, kWarmColdTolerance) << name << " solve " << k;
        EXPECT_FALSE(solver.statistics().reused_hessian);
        EXPECT_FALSE(solver.statistics().reused_active_set);
        EXPECT_FALSE(solver.statistics().retried_cold) << name << " solve " << k;
        EXPECT_EQ(solver.statistics().equality_steps, num_equalities) << name << " solve " << k;
        if (previous_optimal) {
          EXPECT_GT(solver.statistics().warm_start_sides, 0) << name << " solve " << k;
          warm_changes += solver.statistics().active_set_changes();
          cold_changes += cold.statistics().active_set_changes();
          ++num_warm;
        }
        previous_optimal = true;
      }
      EXPECT_LE(restarts, kSolves / 20) << name;
      ASSERT_GT(num_warm, kSolves / 2) << name;
      const double per_solve = static_cast<double>(warm_changes) / num_warm;
      EXPECT_LE(per_solve, scale < 5e-3 ? 2.0 : 4.0) << name;
      EXPECT_LT(4 * warm_changes, cold_changes) << name;
      RecordProperty(
          (ik ? "ik_changes_per_solve_" : "dense_changes_per_solve_") + std::to_string(scale),
          std::to_string(per_solve));
    }
  }
}

// A kept factorisation from a wrong active set (an unrelated g and row
// bounds, same H and A) still gives the exact optimum.
TEST(GoldfarbIdnaniTest, ReusedFactorizationFromAStaleActiveSetIsExact) {
  std::mt19937 rng(22);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 40; ++trial) {
    const QpProblem first =
        trial % 2 == 0 ? MakeDenseQp(24, 48, rng) : MakeIkQp(12, 12, 3, 33, rng);
    GoldfarbIdnaniSolver solver;
    QpSolution solution;
    ASSERT_EQ(solver.Solve(first, solution), QpStatus::kOptimal);
    QpProblem second = first;
    for (int i = 0; i < second.g.size(); ++i) second.g(i) = 10.0 * normal(rng);
    const QpStatus status = solver.Solve(second, solution);
    ASSERT_TRUE(solver.statistics().reused_active_set) << "trial " << trial;
    ASSERT_EQ(status, QpStatus::kOptimal) << solver.last_message();
    EXPECT_TRUE(SatisfiesKkt(second, solution, kKkt, "trial " + std::to_string(trial)));
    EXPECT_LE(DistanceToCold(second, solution), kWarmColdTolerance) << "trial " << trial;
  }
}

// Bounds of previously active sides opened, an inequality turned into an
// equality, redundant equalities, an infeasible problem in between: the
// kept factorisation is adjusted or not used, and every answer is exact.
TEST(GoldfarbIdnaniTest, ReusedFactorizationHandlesChangedBoundsAndStatuses) {
  std::mt19937 rng(23);
  const QpProblem base = MakeDenseQp(24, 48, rng);
  GoldfarbIdnaniSolver solver;
  QpSolution solution;
  ASSERT_EQ(solver.Solve(base, solution), QpStatus::kOptimal);
  // Open every side that is active at the optimum (rows and bounds).
  QpProblem opened = base;
  int num_opened = 0;
  for (int i = 0; i < base.num_constraints(); ++i) {
    if (base.lbA(i) == base.ubA(i)) continue;
    if (solution.constraint_multipliers(i) < 0) opened.lbA(i) = -kQpInfinity, ++num_opened;
    if (solution.constraint_multipliers(i) > 0) opened.ubA(i) = kQpInfinity, ++num_opened;
  }
  for (int j = 0; j < base.num_variables(); ++j) {
    if (base.lb(j) == base.ub(j)) continue;
    if (solution.bound_multipliers(j) < 0) opened.lb(j) = -kQpInfinity, ++num_opened;
    if (solution.bound_multipliers(j) > 0) opened.ub(j) = kQpInfinity, ++num_opened;
  }
  ASSERT_GT(num_opened, 3);
  ASSERT_EQ(solver.Solve(opened, solution), QpStatus::kOptimal) << solver.last_message();
  EXPECT_TRUE(solver.statistics().reused_active_set);
  EXPECT_GE(solver.statistics().drops, num_opened);
  EXPECT_TRUE(SatisfiesKkt(opened, solution, kKkt, "opened"));
  EXPECT_LE(DistanceToCold(opened, solution), kWarmColdTolerance);

  // An inequality row becomes an equality: the pattern changed, rebuilt.
  QpProblem equality = base;
  const int row = base.num_constraints() - 1;
  ASSERT_NE(equality.lbA(row), equality.ubA(row));
  equality.lbA(row) = equality.ubA(row) =
      std::isfinite(base.lbA(row)) ? base.lbA(row) : base.ubA(row);
  ASSERT_EQ(solver.Solve(equality, solution), QpStatus::kOptimal) << solver.last_message();
  EXPECT_FALSE(solver.statistics().reused_active_set);
  EXPECT_TRUE(solver.statistics().reused_hessian);
  EXPECT_TRUE(SatisfiesKkt(equality, solution, kKkt, "equality"));
  EXPECT_LE(DistanceToCold(equality, solution), kWarmColdTolerance);

  // Infeasible in between (same H and A): the status and certificate as from
  // cold, and the next feasible problem is exact.
  QpProblem infeasible = base;
  infeasible.lbA(0) = infeasible.ubA(0) = 1e3;
  ASSERT_EQ(solver.Solve(base, solution), QpStatus::kOptimal);
  ASSERT_EQ(solver.Solve(infeasible, solution), QpStatus::kInfeasible) << solver.last_message();
  EXPECT_TRUE(IsInfeasibilityCertificate(infeasible, solution, 1e-8, 1e-8, "infeasible"));
  ASSERT_EQ(solver.Solve(base, solution), QpStatus::kOptimal);
  EXPECT_FALSE(solver.statistics().reused_active_set);  // nothing to reuse after a failure
  EXPECT_TRUE(SatisfiesKkt(base, solution, kKkt, "after infeasible"));
  EXPECT_LE(DistanceToCold(base, solution), kWarmColdTolerance);

  // Redundant equalities: the active set is rebuilt (their consistency
  // depends on the bounds), the answer is exact.
  QpProblem redundant = base;
  redundant.A.row(row) = 2.0 * base.A.row(0);
  redundant.lbA(row) = redundant.ubA(row) = 2.0 * base.lbA(0);
  ASSERT_EQ(base.lbA(0), base.ubA(0));
  ASSERT_EQ(solver.Solve(redundant, solution), QpStatus::kOptimal) << solver.last_message();
  ASSERT_EQ(solver.Solve(redundant, solution), QpStatus::kOptimal) << solver.last_message();
  EXPECT_FALSE(solver.statistics().reused_active_set);
  EXPECT_TRUE(SatisfiesKkt(redundant, solution, kKkt, "redundant"));
  EXPECT_LE(DistanceToCold(redundant, solution), kWarmColdTolerance);
}

// Only the lower triangle of H is read: a change above the diagonal keeps the
// factorisation; one below it does not. reuse_factorization = false never reuses.
TEST(GoldfarbIdnaniTest, FactorizationIsReusedOnlyForAnUnchangedLowerTriangle) {
  std::mt19937 rng(24);
  const QpProblem base = MakeIkQp(11, 11, 3, 6, rng);
  for (const bool reuse : {true, false}) {
    GoldfarbIdnaniSolver::Options options;
    options.reuse_factorization = reuse;
    GoldfarbIdnaniSolver solver(options);
    QpSolution solution;
    ASSERT_EQ(solver.Solve(base, solution), QpStatus::kOptimal);
    QpProblem upper = base;
    upper.H(0, 5) += 1.0;
    ASSERT_EQ(solver.Solve(upper, solution), QpStatus::kOptimal);
    EXPECT_EQ(solver.statistics().reused_hessian, reuse);
    EXPECT_LE(DistanceToCold(base, solution), kWarmColdTolerance);
    QpProblem lower = base;
    lower.H(5, 0) += 1e-3;
    lower.H(0, 5) += 1e-3;
    ASSERT_EQ(solver.Solve(lower, solution), QpStatus::kOptimal);
    EXPECT_FALSE(solver.statistics().reused_hessian);
    EXPECT_FALSE(solver.statistics().reused_active_set);
    EXPECT_TRUE(SatisfiesKkt(lower, solution, kKkt, "lower"));
    EXPECT_LE(DistanceToCold(lower, solution), kWarmColdTolerance);
    QpProblem moved_a = lower;
    moved_a.A(0, 0) += 1e-3;
    ASSERT_EQ(solver.Solve(moved_a, solution), QpStatus::kOptimal);
    EXPECT_EQ(solver.statistics().reused_hessian, reuse);
    EXPECT_FALSE(solver.statistics().reused_active_set);
    EXPECT_LE(DistanceToCold(moved_a, solution), kWarmColdTolerance);
  }
}

}  // namespace
}  // namespace rcmik::testing
