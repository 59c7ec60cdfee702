// The one conformance suite of the QP backends: every backend on every random
// family (KKT residuals, known optima, infeasibility status and certificates),
// and cross-backend agreement of the in-house solver with the Ipopt reference.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <tuple>

#include "rcmik/solvers/qp/goldfarb_idnani.h"
#include "tests/solvers/qp/qp_kkt.h"
#include "tests/solvers/qp/qp_test_problems.h"
#include "tests/support/ipopt_qp_solver.h"

namespace rcmik::testing {
namespace {

enum class Backend { kGoldfarbIdnani, kIpopt };

// Problems per family: many for the microsecond in-house solver, few for the
// millisecond reference (suite runtime budget ~60 s in Release).
constexpr int kInHouseProblemsPerFamily = 2000;
constexpr int kReferenceProblemsPerFamily = 25;
constexpr int kAgreementProblemsPerFamily = 40;
// Failures reported per test before it stops (keeps logs readable).
constexpr int kMaxReportedFailures = 5;

// KKT tolerances. The active-set solver solves the KKT system directly, so
// its residuals are rounding-level (measured <= 5e-13 on these families); the
// interior-point reference stops at relative tol 1e-12 (measured <= 1.1e-12).
constexpr KktTolerances kInHouseKkt{1e-10, 1e-10, 1e-10, 1e-10};
constexpr KktTolerances kReferenceKkt{1e-10, 1e-10, 1e-10, 1e-10};
// cond(H) = 1e8: rounding in H x is ~eps * cond = 2e-8 relative (measured
// <= 6e-9 for both backends).
constexpr KktTolerances kIllConditionedKkt{1e-7, 1e-10, 1e-10, 1e-7};

// Distance to a constructed optimum, relative to 1 + ||x*||_inf. The
// interior-point reference approaches weakly active sides (y = 0 at a tight
// side) only like sqrt(mu), so its x is accurate to ~1e-6 there.
constexpr double kInHouseKnownSolutionTolerance = 1e-9;
constexpr double kReferenceKnownSolutionTolerance = 1e-5;
// Warm re-solve of the same problem vs the first solve, relative.
constexpr double kWarmResolveTolerance = 1e-9;
// Agreement of x between backends, relative to 1 + ||x||_inf: tight where the
// reference converges fast, looser on weakly active sides (see above) and
// with cond(H) = 1e8 (reference tolerance relative to the 1e8 data scale).
constexpr double kAgreementTolerance = 1e-7;
constexpr double kDegenerateAgreementTolerance = 1e-5;
constexpr double kIllConditionedAgreementTolerance = 1e-5;
// Relative objective agreement.
constexpr double kObjectiveAgreementTolerance = 1e-8;
// Certificate checks: relative residual of A^T y_A + y_b, and minimum value.
constexpr double kCertificateResidualTolerance = 1e-8;
constexpr double kCertificateValueTolerance = 1e-8;
// Ipopt assumes linearly independent equality gradients (LICQ); with
// duplicated / dependent equalities it may stop without an optimum
// (restoration failure, iteration limit). At most this fraction may fail.
constexpr double kReferenceRedundantFailureFraction = 0.5;

std::unique_ptr<QpSolver> MakeSolver(Backend backend) {
  if (backend == Backend::kGoldfarbIdnani) return std::make_unique<GoldfarbIdnaniSolver>();
  return std::make_unique<IpoptQpSolver>();
}

std::string BackendName(Backend backend) {
  return backend == Backend::kGoldfarbIdnani ? "GoldfarbIdnani" : "Ipopt";
}

const KktTolerances& Tolerances(Backend backend, QpFamily family) {
  if (family == QpFamily::kIllConditioned) return kIllConditionedKkt;
  return backend == Backend::kGoldfarbIdnani ? kInHouseKkt : kReferenceKkt;
}

bool ReferenceMayFail(Backend backend, QpFamily family) {
  return backend == Backend::kIpopt && family == QpFamily::kRedundantEqualities;
}

double RelativeDistance(const VectorX& a, const VectorX& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

class QpConformanceTest : public ::testing::TestWithParam<std::tuple<Backend, QpFamily>> {};

TEST_P(QpConformanceTest, SolvesFamily) {
  const auto [backend, family] = GetParam();
  std::unique_ptr<QpSolver> solver = MakeSolver(backend);
  const int count =
      backend == Backend::kGoldfarbIdnani ? kInHouseProblemsPerFamily : kReferenceProblemsPerFamily;
  int failures = 0;
  int reference_failures = 0;
  for (int seed = 0; seed < count && failures < kMaxReportedFailures; ++seed) {
    const TestQp test = MakeTestQp(family, seed);
    ASSERT_EQ(test.problem.Validate(), "") << test.description;
    QpSolution solution;
    solver->Solve(test.problem, solution);
    const std::string where = test.description + " [" + std::string(solver->name()) + ": " +
                              std::string(solver->last_message()) + "]";
    bool ok = true;
    if (test.feasible && solution.status != QpStatus::kOptimal &&
        ReferenceMayFail(backend, family)) {
      ++reference_failures;
      continue;
    }
    if (test.feasible) {
      ok &= solution.status == QpStatus::kOptimal;
      EXPECT_EQ(solution.status, QpStatus::kOptimal) << where << "\n" << Describe(solution);
      const ::testing::AssertionResult kkt =
          SatisfiesKkt(test.problem, solution, Tolerances(backend, family), where);
      ok &= static_cast<bool>(kkt);
      EXPECT_TRUE(kkt);
      if (test.known_x.size() > 0) {
        const double tolerance = backend == Backend::kGoldfarbIdnani
                                     ? kInHouseKnownSolutionTolerance
                                     : kReferenceKnownSolutionTolerance;
        const double distance = RelativeDistance(solution.x, test.known_x);
        ok &= distance <= tolerance;
        EXPECT_LE(distance, tolerance)
            << where << "\n  known x* = " << test.known_x.transpose() << "\n"
            << Describe(solution);
      }
    } else {
      ok &= solution.status == QpStatus::kInfeasible;
      EXPECT_EQ(solution.status, QpStatus::kInfeasible) << where << "\n" << Describe(solution);
      if (backend == Backend::kGoldfarbIdnani) {
        const ::testing::AssertionResult certificate =
            IsInfeasibilityCertificate(test.problem, solution, kCertificateResidualTolerance,
                                       kCertificateValueTolerance, where);
        ok &= static_cast<bool>(certificate);
        EXPECT_TRUE(certificate);
      }
    }
    if (backend == Backend::kGoldfarbIdnani && solution.status == QpStatus::kOptimal) {
      // A warm re-solve of the same problem must reproduce the solution.
      QpSolution again;
      solver->Solve(test.problem, again);
      const double distance = RelativeDistance(again.x, solution.x);
      ok &= again.status == QpStatus::kOptimal && distance <= kWarmResolveTolerance;
      EXPECT_EQ(again.status, QpStatus::kOptimal) << where << " (warm re-solve)";
      EXPECT_LE(distance, kWarmResolveTolerance) << where << " (warm re-solve)\n"
                                                 << Describe(solution) << "\n"
                                                 << Describe(again);
    }
    if (!ok) ++failures;
  }
  EXPECT_LE(reference_failures, kReferenceRedundantFailureFraction * count)
      << "the reference failed on " << reference_failures << " of " << count << " problems";
}

std::string ConformanceName(const ::testing::TestParamInfo<std::tuple<Backend, QpFamily>>& info) {
  return BackendName(std::get<0>(info.param)) + "_" +
         std::string(FamilyName(std::get<1>(info.param)));
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, QpConformanceTest,
                         ::testing::Combine(::testing::Values(Backend::kGoldfarbIdnani,
                                                              Backend::kIpopt),
                                            ::testing::ValuesIn(kAllQpFamilies)),
                         ConformanceName);

class QpAgreementTest : public ::testing::TestWithParam<QpFamily> {};

TEST_P(QpAgreementTest, InHouseMatchesReference) {
  const QpFamily family = GetParam();
  GoldfarbIdnaniSolver in_house;
  IpoptQpSolver reference;
  double x_tolerance = kAgreementTolerance;
  if (family == QpFamily::kDegenerate) x_tolerance = kDegenerateAgreementTolerance;
  if (family == QpFamily::kIllConditioned) x_tolerance = kIllConditionedAgreementTolerance;
  int failures = 0;
  int reference_failures = 0;
  for (int seed = 10000;
       seed < 10000 + kAgreementProblemsPerFamily && failures < kMaxReportedFailures; ++seed) {
    const TestQp test = MakeTestQp(family, seed);
    QpSolution a;
    QpSolution b;
    in_house.Solve(test.problem, a);
    reference.Solve(test.problem, b);
    const std::string where = test.description +
                              " [in-house: " + std::string(in_house.last_message()) +
                              "; reference: " + std::string(reference.last_message()) + "]";
    const std::string both = "\nin-house:  " + Describe(a) + "\nreference: " + Describe(b);
    if (b.status != QpStatus::kOptimal && test.feasible &&
        ReferenceMayFail(Backend::kIpopt, family)) {
      ++reference_failures;
      continue;
    }
    bool ok = a.status == b.status;
    EXPECT_EQ(a.status, b.status) << where << both;
    if (test.feasible && a.status == QpStatus::kOptimal && b.status == QpStatus::kOptimal) {
      const double distance = RelativeDistance(a.x, b.x);
      const double objective_gap =
          std::abs(a.objective - b.objective) / (1.0 + std::abs(b.objective));
      ok &= distance <= x_tolerance && objective_gap <= kObjectiveAgreementTolerance;
      EXPECT_LE(distance, x_tolerance) << where << both;
      EXPECT_LE(objective_gap, kObjectiveAgreementTolerance) << where << both;
    }
    if (!ok) ++failures;
  }
  EXPECT_LE(reference_failures, kReferenceRedundantFailureFraction * kAgreementProblemsPerFamily)
      << "the reference failed on " << reference_failures << " problems";
}

std::string AgreementName(const ::testing::TestParamInfo<QpFamily>& info) {
  return std::string(FamilyName(info.param));
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, QpAgreementTest, ::testing::ValuesIn(kAllQpFamilies),
                         AgreementName);

}  // namespace
}  // namespace rcmik::testing
