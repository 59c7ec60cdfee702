#include "tests/solvers/qp/qp_kkt.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rcmik::testing {
namespace {

const Eigen::IOFormat kRow(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[",
                           "]");

double InfNorm(const VectorX& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

// Scale of the stationarity terms.
double StationarityScale(const QpProblem& p, const QpSolution& s) {
  const VectorX Hx = p.H * s.x;
  const VectorX Aty = p.A.transpose() * s.constraint_multipliers;
  return std::max({1.0, InfNorm(Hx), InfNorm(p.g), InfNorm(Aty), InfNorm(s.bound_multipliers)});
}

// Per-constraint contributions of value v in [lo, up] with multiplier y.
void Accumulate(double v, double lo, double up, double y, double row_norm, double scale,
                double x_scale, KktResiduals& r) {
  const double below = std::isfinite(lo) ? (lo - v) / (1.0 + std::abs(lo)) : 0.0;
  const double above = std::isfinite(up) ? (v - up) / (1.0 + std::abs(up)) : 0.0;
  r.primal = std::max({r.primal, below / row_norm, above / row_norm});
  // y > 0 needs a finite upper side, y < 0 a finite lower side.
  if (!std::isfinite(up)) r.dual_sign = std::max(r.dual_sign, std::max(y, 0.0) / scale);
  if (!std::isfinite(lo)) r.dual_sign = std::max(r.dual_sign, std::max(-y, 0.0) / scale);
  double gap = 0.0;
  if (y > 0 && std::isfinite(up)) gap = std::abs(up - v) * y;
  if (y < 0 && std::isfinite(lo)) gap = std::abs(v - lo) * -y;
  r.complementarity = std::max(r.complementarity, gap / (scale * x_scale));
}

}  // namespace

KktResiduals ComputeKkt(const QpProblem& p, const QpSolution& s) {
  KktResiduals r;
  const double scale = StationarityScale(p, s);
  const VectorX residual =
      p.H * s.x + p.g + p.A.transpose() * s.constraint_multipliers + s.bound_multipliers;
  r.stationarity = InfNorm(residual) / scale;
  const double x_scale = 1.0 + InfNorm(s.x);
  for (int j = 0; j < p.num_variables(); ++j) {
    Accumulate(s.x(j), p.lb(j), p.ub(j), s.bound_multipliers(j), 1.0, scale, x_scale, r);
  }
  const VectorX Ax = p.A * s.x;
  for (int i = 0; i < p.num_constraints(); ++i) {
    const double norm = std::max(p.A.row(i).norm(), 1e-300);
    Accumulate(Ax(i), p.lbA(i), p.ubA(i), s.constraint_multipliers(i), norm, scale, x_scale, r);
  }
  return r;
}

std::string Describe(const QpSolution& s) {
  std::ostringstream out;
  out << "status " << ToString(s.status) << ", iterations " << s.iterations << ", objective "
      << s.objective << "\n  x   = " << s.x.transpose().format(kRow)
      << "\n  y_b = " << s.bound_multipliers.transpose().format(kRow)
      << "\n  y_A = " << s.constraint_multipliers.transpose().format(kRow);
  return out.str();
}

::testing::AssertionResult SatisfiesKkt(const QpProblem& problem, const QpSolution& solution,
                                        const KktTolerances& tol, const std::string& description) {
  const KktResiduals r = ComputeKkt(problem, solution);
  if (r.stationarity <= tol.stationarity && r.primal <= tol.primal &&
      r.dual_sign <= tol.dual_sign && r.complementarity <= tol.complementarity) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << description << ": KKT residuals (value / tolerance): stationarity " << r.stationarity
         << " / " << tol.stationarity << ", primal " << r.primal << " / " << tol.primal
         << ", dual sign " << r.dual_sign << " / " << tol.dual_sign << ", complementarity "
         << r.complementarity << " / " << tol.complementarity << "\n"
         << Describe(solution);
}

::testing::AssertionResult IsInfeasibilityCertificate(const QpProblem& p, const QpSolution& s,
                                                      double residual_tolerance,
                                                      double value_tolerance,
                                                      const std::string& description) {
  const VectorX& y_b = s.bound_multipliers;
  const VectorX& y_A = s.constraint_multipliers;
  double value = 0.0;
  double scale = 0.0;  // sum |y_i| (1 + |side_i|)
  bool uses_open_side = false;
  auto add = [&](double y, double lo, double up) {
    if (y < 0) {
      if (!std::isfinite(lo)) uses_open_side = true;
      value += -y * lo;
      scale += -y * (1.0 + std::abs(lo));
    } else if (y > 0) {
      if (!std::isfinite(up)) uses_open_side = true;
      value -= y * up;
      scale += y * (1.0 + std::abs(up));
    }
  };
  for (int j = 0; j < p.num_variables(); ++j) add(y_b(j), p.lb(j), p.ub(j));
  for (int i = 0; i < p.num_constraints(); ++i) add(y_A(i), p.lbA(i), p.ubA(i));
  const VectorX combination = p.A.transpose() * y_A + y_b;
  const double combination_scale =
      std::max({1e-300, InfNorm(p.A.cwiseAbs().transpose() * y_A.cwiseAbs()), InfNorm(y_b)});
  const double residual = InfNorm(combination) / combination_scale;
  if (s.has_certificate && !uses_open_side && scale > 0 && residual <= residual_tolerance &&
      value > value_tolerance * scale) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << description << ": not an infeasibility certificate: has_certificate "
         << s.has_certificate << ", uses an open side " << uses_open_side
         << ", ||A^T y_A + y_b|| relative " << residual << " (tolerance " << residual_tolerance
         << "), value " << value << " vs " << value_tolerance << " * " << scale << "\n"
         << Describe(s);
}

}  // namespace rcmik::testing
