// Seeded random QP families for the QP backend tests and benchmarks.
#pragma once

#include <random>
#include <string>
#include <string_view>

#include "rcmik/solvers/qp/qp_problem.h"

namespace rcmik::testing {

enum class QpFamily {
  kBoxOnly,              // box bounds only (some sides open, some fixed)
  kEqualityOnly,         // consistent, independent equality rows
  kInequalityOnly,       // one- and two-sided inequality rows
  kMixed,                // bounds + equalities + inequalities
  kDegenerate,           // known solution with many (weakly) active sides
  kRedundantEqualities,  // duplicated / dependent consistent equalities
  kIllConditioned,       // cond(H) = 1e8, bounds + rows
  kIkShape,              // H = J^T J + damping with slacks, joint-velocity box
  kInfeasibleRows,       // inconsistent rows (equalities or inequalities)
  kInfeasibleBoxVsRows,  // a row that the box cannot satisfy
};

inline constexpr QpFamily kAllQpFamilies[] = {
    QpFamily::kBoxOnly,        QpFamily::kEqualityOnly,
    QpFamily::kInequalityOnly, QpFamily::kMixed,
    QpFamily::kDegenerate,     QpFamily::kRedundantEqualities,
    QpFamily::kIllConditioned, QpFamily::kIkShape,
    QpFamily::kInfeasibleRows, QpFamily::kInfeasibleBoxVsRows};

std::string_view FamilyName(QpFamily family);
bool IsFeasibleFamily(QpFamily family);

struct TestQp {
  QpProblem problem;
  bool feasible = true;
  VectorX known_x;          // the exact optimum when the family constructs it, else empty
  std::string description;  // family, seed and sizes, for failure messages
};

// A random problem of the family; n is drawn in [2, max_variables] (the IK
// family uses its own sizes). Deterministic in (family, seed).
TestQp MakeTestQp(QpFamily family, unsigned seed, int max_variables = 60);

// Random symmetric positive definite n x n matrix with the given condition.
MatrixX RandomSpd(int n, double condition, std::mt19937& rng);

// The IK-shaped problem of the benchmarks: n_joints joint velocities plus
// n_slacks task slacks, task rows [J_t, -I] x = v, num_rcm_rows equality rows
// on the joints, num_inequalities one-sided rows and a velocity box.
QpProblem MakeIkQp(int n_joints, int n_slacks, int num_rcm_rows, int num_inequalities,
                   std::mt19937& rng);

// Random feasible problem with n variables, finite two-sided box on every
// variable and m general rows (a quarter of them equalities).
QpProblem MakeDenseQp(int n, int m, std::mt19937& rng);

}  // namespace rcmik::testing
