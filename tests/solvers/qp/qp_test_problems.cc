#include "tests/solvers/qp/qp_test_problems.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace rcmik::testing {
namespace {

double Uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

int UniformInt(std::mt19937& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

bool Chance(std::mt19937& rng, double p) { return Uniform(rng, 0.0, 1.0) < p; }

MatrixX Gaussian(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixX M(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) M(i, j) = normal(rng);
  }
  return M;
}

double LogUniform(std::mt19937& rng, double lo, double hi) {
  return std::exp(Uniform(rng, std::log(lo), std::log(hi)));
}

// Box around x_feasible: widths in [0.05, 1], some sides open, some fixed.
void RandomBox(const VectorX& x_feasible, double open_probability, double fixed_probability,
               std::mt19937& rng, QpProblem& qp) {
  for (int j = 0; j < x_feasible.size(); ++j) {
    if (Chance(rng, fixed_probability)) {
      qp.lb(j) = qp.ub(j) = x_feasible(j);
      continue;
    }
    qp.lb(j) = Chance(rng, open_probability) ? -kQpInfinity : x_feasible(j) - Uniform(rng, 0.05, 1);
    qp.ub(j) = Chance(rng, open_probability) ? kQpInfinity : x_feasible(j) + Uniform(rng, 0.05, 1);
  }
}

// Rows [first, first + count) of A as random inequalities satisfied by x_feasible.
void RandomInequalities(int first, int count, const VectorX& x_feasible, std::mt19937& rng,
                        QpProblem& qp) {
  const int n = static_cast<int>(x_feasible.size());
  qp.A.middleRows(first, count) = Gaussian(count, n, rng);
  for (int i = first; i < first + count; ++i) {
    const double value = qp.A.row(i).dot(x_feasible);
    const double kind = Uniform(rng, 0, 1);
    qp.lbA(i) = kind < 0.35 ? -kQpInfinity : value - Uniform(rng, 0.0, 1.0);
    qp.ubA(i) = kind > 0.65 ? kQpInfinity : value + Uniform(rng, 0.0, 1.0);
  }
}

// Rows [first, first + count) as random equalities through x_feasible.
void RandomEqualities(int first, int count, const VectorX& x_feasible, std::mt19937& rng,
                      QpProblem& qp) {
  const int n = static_cast<int>(x_feasible.size());
  qp.A.middleRows(first, count) = Gaussian(count, n, rng);
  for (int i = first; i < first + count; ++i) {
    qp.lbA(i) = qp.ubA(i) = qp.A.row(i).dot(x_feasible);
  }
}

VectorX RandomVector(int n, double scale, std::mt19937& rng) {
  return scale * Gaussian(n, 1, rng).col(0);
}

// Cost that pulls the unconstrained optimum far out of the feasible region.
void RandomCost(int n, double condition, std::mt19937& rng, QpProblem& qp) {
  qp.H = RandomSpd(n, condition, rng);
  qp.g = RandomVector(n, 3.0 * std::sqrt(condition), rng);
}

// Minimiser x_star with chosen active sides: g = -(H x* + A^T y_A + y_b).
// Every side tight at x_star, a fraction of them weakly active (y = 0).
TestQp Degenerate(int n, std::mt19937& rng) {
  const int m = UniformInt(rng, n / 2, 2 * n);
  TestQp test;
  QpProblem& qp = test.problem;
  qp.Resize(n, m);
  qp.H = RandomSpd(n, LogUniform(rng, 1, 1e3), rng);
  const VectorX x_star = RandomVector(n, 1.0, rng);
  VectorX y_b = VectorX::Zero(n);
  VectorX y_A = VectorX::Zero(m);
  qp.A = Gaussian(m, n, rng);
  // Rows on the degenerate "fan" through x_star: more tight sides than n.
  for (int i = 0; i < m; ++i) {
    const double value = qp.A.row(i).dot(x_star);
    const double kind = Uniform(rng, 0, 1);
    if (kind < 0.3) {  // tight at the upper side
      qp.ubA(i) = value;
      qp.lbA(i) = Chance(rng, 0.5) ? -kQpInfinity : value - 1;
      y_A(i) = Chance(rng, 0.4) ? 0.0 : Uniform(rng, 0.1, 2);
    } else if (kind < 0.6) {  // tight at the lower side
      qp.lbA(i) = value;
      qp.ubA(i) = Chance(rng, 0.5) ? kQpInfinity : value + 1;
      y_A(i) = Chance(rng, 0.4) ? 0.0 : -Uniform(rng, 0.1, 2);
    } else {  // inactive
      qp.lbA(i) = value - Uniform(rng, 0.1, 1);
      qp.ubA(i) = value + Uniform(rng, 0.1, 1);
    }
  }
  for (int j = 0; j < n; ++j) {
    const double kind = Uniform(rng, 0, 1);
    if (kind < 0.3) {
      qp.ub(j) = x_star(j);
      qp.lb(j) = x_star(j) - 1;
      y_b(j) = Chance(rng, 0.4) ? 0.0 : Uniform(rng, 0.1, 2);
    } else if (kind < 0.6) {
      qp.lb(j) = x_star(j);
      qp.ub(j) = Chance(rng, 0.5) ? kQpInfinity : x_star(j) + 1;
      y_b(j) = Chance(rng, 0.4) ? 0.0 : -Uniform(rng, 0.1, 2);
    } else {
      qp.lb(j) = x_star(j) - Uniform(rng, 0.1, 1);
      qp.ub(j) = x_star(j) + Uniform(rng, 0.1, 1);
    }
  }
  qp.g = -(qp.H * x_star + qp.A.transpose() * y_A + y_b);
  test.known_x = x_star;
  return test;
}

}  // namespace

std::string_view FamilyName(QpFamily family) {
  switch (family) {
    case QpFamily::kBoxOnly:
      return "BoxOnly";
    case QpFamily::kEqualityOnly:
      return "EqualityOnly";
    case QpFamily::kInequalityOnly:
      return "InequalityOnly";
    case QpFamily::kMixed:
      return "Mixed";
    case QpFamily::kDegenerate:
      return "Degenerate";
    case QpFamily::kRedundantEqualities:
      return "RedundantEqualities";
    case QpFamily::kIllConditioned:
      return "IllConditioned";
    case QpFamily::kIkShape:
      return "IkShape";
    case QpFamily::kInfeasibleRows:
      return "InfeasibleRows";
    case QpFamily::kInfeasibleBoxVsRows:
      return "InfeasibleBoxVsRows";
  }
  return "Unknown";
}

bool IsFeasibleFamily(QpFamily family) {
  return family != QpFamily::kInfeasibleRows && family != QpFamily::kInfeasibleBoxVsRows;
}

MatrixX RandomSpd(int n, double condition, std::mt19937& rng) {
  const MatrixX Q = Eigen::HouseholderQR<MatrixX>(Gaussian(n, n, rng)).householderQ();
  VectorX spectrum(n);
  for (int i = 0; i < n; ++i) {
    spectrum(i) = n == 1 ? 1.0 : std::pow(condition, static_cast<double>(i) / (n - 1));
  }
  MatrixX H = Q * spectrum.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

QpProblem MakeIkQp(int n_joints, int n_slacks, int num_rcm_rows, int num_inequalities,
                   std::mt19937& rng) {
  const int n = n_joints + n_slacks;
  const int m = n_slacks + num_rcm_rows + num_inequalities;
  QpProblem qp(n, m);
  const MatrixX J = Gaussian(6, n_joints, rng);
  const double damping = LogUniform(rng, 1e-4, 1e-1);
  const double slack_weight = LogUniform(rng, 1, 1e3);
  qp.H.setZero();
  qp.H.topLeftCorner(n_joints, n_joints) =
      J.transpose() * J + damping * MatrixX::Identity(n_joints, n_joints);
  qp.H.bottomRightCorner(n_slacks, n_slacks) = slack_weight * MatrixX::Identity(n_slacks, n_slacks);
  const VectorX twist = RandomVector(6, 1.0, rng);
  qp.g.setZero();
  qp.g.head(n_joints) = -J.transpose() * twist;
  const double max_velocity = Uniform(rng, 0.3, 2.0);
  qp.lb.head(n_joints).setConstant(-max_velocity);
  qp.ub.head(n_joints).setConstant(max_velocity);
  // A feasible joint velocity inside the box for the hard rows.
  VectorX q_feasible(n_joints);
  for (int j = 0; j < n_joints; ++j) q_feasible(j) = Uniform(rng, -0.5, 0.5) * max_velocity;
  // Secondary task rows with slacks: [J_t, -I] x = v.
  qp.A.topLeftCorner(n_slacks, n_joints) = Gaussian(n_slacks, n_joints, rng);
  qp.A.block(0, n_joints, n_slacks, n_slacks) = -MatrixX::Identity(n_slacks, n_slacks);
  const VectorX task_velocity = RandomVector(n_slacks, 1.0, rng);
  qp.lbA.head(n_slacks) = task_velocity;
  qp.ubA.head(n_slacks) = task_velocity;
  // RCM rows (hard equalities on the joints) and one-sided limit rows.
  int row = n_slacks;
  for (int k = 0; k < num_rcm_rows; ++k, ++row) {
    qp.A.row(row).head(n_joints) = Gaussian(1, n_joints, rng);
    qp.lbA(row) = qp.ubA(row) = qp.A.row(row).head(n_joints).dot(q_feasible);
  }
  for (int k = 0; k < num_inequalities; ++k, ++row) {
    qp.A.row(row).head(n_joints) = Gaussian(1, n_joints, rng);
    qp.ubA(row) = qp.A.row(row).head(n_joints).dot(q_feasible) + Uniform(rng, 0.0, 0.3);
  }
  return qp;
}

QpProblem MakeDenseQp(int n, int m, std::mt19937& rng) {
  QpProblem qp(n, m);
  RandomCost(n, LogUniform(rng, 10, 1e3), rng, qp);
  const VectorX x_feasible = RandomVector(n, 0.5, rng);
  RandomBox(x_feasible, 0.0, 0.0, rng, qp);
  const int num_equalities = m / 4;
  RandomEqualities(0, num_equalities, x_feasible, rng, qp);
  RandomInequalities(num_equalities, m - num_equalities, x_feasible, rng, qp);
  return qp;
}

TestQp MakeTestQp(QpFamily family, unsigned seed, int max_variables) {
  std::mt19937 rng(seed * 2654435761u + static_cast<unsigned>(family) * 97u + 1u);
  int n = UniformInt(rng, 2, std::max(2, max_variables));
  TestQp test;
  test.feasible = IsFeasibleFamily(family);
  QpProblem& qp = test.problem;
  const double condition = LogUniform(rng, 1, 1e4);
  switch (family) {
    case QpFamily::kBoxOnly: {
      qp.Resize(n, 0);
      RandomCost(n, condition, rng, qp);
      RandomBox(RandomVector(n, 0.5, rng), 0.15, 0.05, rng, qp);
      break;
    }
    case QpFamily::kEqualityOnly: {
      const int m = UniformInt(rng, 1, n - 1);
      qp.Resize(n, m);
      RandomCost(n, condition, rng, qp);
      RandomEqualities(0, m, RandomVector(n, 0.5, rng), rng, qp);
      break;
    }
    case QpFamily::kInequalityOnly: {
      const int m = UniformInt(rng, 1, std::min(2 * n, 90));
      qp.Resize(n, m);
      RandomCost(n, condition, rng, qp);
      RandomInequalities(0, m, RandomVector(n, 0.5, rng), rng, qp);
      break;
    }
    case QpFamily::kMixed: {
      const int num_equalities = UniformInt(rng, 0, n / 2);
      const int num_inequalities = UniformInt(rng, 0, std::min(2 * n, 60));
      qp.Resize(n, num_equalities + num_inequalities);
      RandomCost(n, condition, rng, qp);
      const VectorX x_feasible = RandomVector(n, 0.5, rng);
      RandomBox(x_feasible, 0.2, 0.03, rng, qp);
      RandomEqualities(0, num_equalities, x_feasible, rng, qp);
      RandomInequalities(num_equalities, num_inequalities, x_feasible, rng, qp);
      break;
    }
    case QpFamily::kDegenerate: {
      test = Degenerate(n, rng);
      break;
    }
    case QpFamily::kRedundantEqualities: {
      n = std::max(n, 3);
      // k independent equalities, then copies / combinations of them.
      const int k = UniformInt(rng, 1, std::max(1, n / 2 - 1));
      const int extra = UniformInt(rng, 1, n - 1 - k);
      const int num_inequalities = UniformInt(rng, 0, n);
      qp.Resize(n, k + extra + num_inequalities);
      RandomCost(n, condition, rng, qp);
      const VectorX x_feasible = RandomVector(n, 0.5, rng);
      RandomBox(x_feasible, 0.3, 0.0, rng, qp);
      RandomEqualities(0, k, x_feasible, rng, qp);
      for (int i = k; i < k + extra; ++i) {
        const VectorX weights = Chance(rng, 0.5) ? VectorX::Unit(k, UniformInt(rng, 0, k - 1))
                                                 : RandomVector(k, 1.0, rng);
        qp.A.row(i) = weights.transpose() * qp.A.topRows(k);
        qp.lbA(i) = qp.ubA(i) = weights.dot(qp.lbA.head(k));
      }
      RandomInequalities(k + extra, num_inequalities, x_feasible, rng, qp);
      break;
    }
    case QpFamily::kIllConditioned: {
      n = std::min(n, 30);
      const int m = UniformInt(rng, 0, n);
      qp.Resize(n, m);
      qp.H = RandomSpd(n, 1e8, rng);
      qp.g = RandomVector(n, 1e3, rng);
      const VectorX x_feasible = RandomVector(n, 0.5, rng);
      RandomBox(x_feasible, 0.3, 0.0, rng, qp);
      const int num_equalities = UniformInt(rng, 0, m / 3);
      RandomEqualities(0, num_equalities, x_feasible, rng, qp);
      RandomInequalities(num_equalities, m - num_equalities, x_feasible, rng, qp);
      break;
    }
    case QpFamily::kIkShape: {
      const int n_joints = UniformInt(rng, 6, 11);
      const int n_slacks = UniformInt(rng, 3, n_joints);
      qp = MakeIkQp(n_joints, n_slacks, UniformInt(rng, 0, 3), UniformInt(rng, 0, 8), rng);
      n = qp.num_variables();
      break;
    }
    case QpFamily::kInfeasibleRows: {
      n = std::min(n, 30);
      const int base = UniformInt(rng, 1, std::max(1, n - 2));
      const int num_inequalities = UniformInt(rng, 0, n);
      qp.Resize(n, base + 3 + num_inequalities);
      RandomCost(n, condition, rng, qp);
      const VectorX x_feasible = RandomVector(n, 0.5, rng);
      RandomBox(x_feasible, 0.5, 0.0, rng, qp);
      RandomEqualities(0, base, x_feasible, rng, qp);
      RandomInequalities(base + 3, num_inequalities, x_feasible, rng, qp);
      const VectorX a1 = RandomVector(n, 1.0, rng);
      const VectorX a2 = RandomVector(n, 1.0, rng);
      switch (UniformInt(rng, 0, 2)) {
        case 0:  // an equality repeated (scaled) with a shifted right-hand side
          qp.A.row(base) = -2.0 * qp.A.row(0);
          qp.lbA(base) = qp.ubA(base) = -2.0 * (qp.lbA(0) + Uniform(rng, 0.1, 1.0));
          break;
        case 1:  // a^T x >= c + 1 and 3 a^T x <= 3 c
          qp.A.row(base) = a1.transpose();
          qp.lbA(base) = a1.dot(x_feasible) + 1.0;
          qp.A.row(base + 1) = 3.0 * a1.transpose();
          qp.ubA(base + 1) = 3.0 * a1.dot(x_feasible);
          break;
        default:  // a1^T x >= 1, a2^T x >= 1, (a1 + a2)^T x <= 1.5
          qp.A.row(base) = a1.transpose();
          qp.lbA(base) = 1.0;
          qp.A.row(base + 1) = a2.transpose();
          qp.lbA(base + 1) = 1.0;
          qp.A.row(base + 2) = (a1 + a2).transpose();
          qp.ubA(base + 2) = 1.5;
          break;
      }
      break;
    }
    case QpFamily::kInfeasibleBoxVsRows: {
      n = std::min(n, 30);
      const int m = UniformInt(rng, 1, n);
      qp.Resize(n, m);
      RandomCost(n, condition, rng, qp);
      VectorX x_feasible = RandomVector(n, 0.5, rng);
      RandomBox(x_feasible, 0.0, 0.0, rng, qp);
      RandomInequalities(0, m, x_feasible, rng, qp);
      // Row k exceeds the largest value a^T x can take on the box.
      const int k = UniformInt(rng, 0, m - 1);
      double box_max = 0.0;
      for (int j = 0; j < n; ++j) {
        const double a = qp.A(k, j);
        box_max += a > 0 ? a * qp.ub(j) : a * qp.lb(j);
      }
      if (Chance(rng, 0.5)) {
        qp.lbA(k) = box_max + Uniform(rng, 0.05, 1.0);
        qp.ubA(k) = kQpInfinity;
      } else {
        qp.lbA(k) = qp.ubA(k) = box_max + Uniform(rng, 0.05, 1.0);
      }
      break;
    }
  }
  std::ostringstream description;
  description << FamilyName(family) << " seed " << seed << " (n = " << qp.num_variables()
              << ", m = " << qp.num_constraints() << ")";
  test.description = description.str();
  test.feasible = IsFeasibleFamily(family);
  return test;
}

}  // namespace rcmik::testing
