#include "rcmik/solvers/qp/qp_problem.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rcmik {
namespace {

// Relative asymmetry of H accepted by Validate() (rounding of A^T A etc.).
constexpr double kSymmetryTolerance = 1e-10;

std::string SizeMessage(const char* field, Eigen::Index rows, Eigen::Index cols,
                        Eigen::Index want_rows, Eigen::Index want_cols) {
  std::ostringstream out;
  out << "QpProblem: " << field << " is " << rows << " x " << cols << ", expected " << want_rows
      << " x " << want_cols;
  return out.str();
}

// First non-finite entry of a matrix, as a message, or "".
std::string NonFiniteMessage(const char* field, const MatrixX& matrix) {
  for (Eigen::Index j = 0; j < matrix.cols(); ++j) {
    for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
      if (!std::isfinite(matrix(i, j))) {
        std::ostringstream out;
        out << "QpProblem: " << field << "(" << i << ", " << j << ") = " << matrix(i, j)
            << " is not finite";
        return out.str();
      }
    }
  }
  return "";
}

std::string BoundsMessage(const char* lower_name, const char* upper_name, const VectorX& lower,
                          const VectorX& upper) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    std::ostringstream out;
    if (std::isnan(lower(i)) || std::isnan(upper(i))) {
      out << "QpProblem: " << lower_name << "(" << i << ") or " << upper_name << "(" << i
          << ") is NaN";
    } else if (lower(i) > upper(i)) {
      out << "QpProblem: " << lower_name << "(" << i << ") = " << lower(i) << " > " << upper_name
          << "(" << i << ") = " << upper(i);
    } else if (lower(i) == kQpInfinity) {
      out << "QpProblem: " << lower_name << "(" << i << ") = +inf";
    } else if (upper(i) == -kQpInfinity) {
      out << "QpProblem: " << upper_name << "(" << i << ") = -inf";
    } else {
      continue;
    }
    return out.str();
  }
  return "";
}

}  // namespace

void QpProblem::Resize(int num_variables, int num_constraints) {
  H = MatrixX::Identity(num_variables, num_variables);
  g = VectorX::Zero(num_variables);
  lb = VectorX::Constant(num_variables, -kQpInfinity);
  ub = VectorX::Constant(num_variables, kQpInfinity);
  A = MatrixX::Zero(num_constraints, num_variables);
  lbA = VectorX::Constant(num_constraints, -kQpInfinity);
  ubA = VectorX::Constant(num_constraints, kQpInfinity);
}

std::string QpProblem::Validate() const {
  const Eigen::Index n = g.size();
  const Eigen::Index m = A.rows();
  if (n == 0) return "QpProblem: g has size 0, need at least one variable";
  if (H.rows() != n || H.cols() != n) return SizeMessage("H", H.rows(), H.cols(), n, n);
  if (lb.size() != n) return SizeMessage("lb", lb.size(), 1, n, 1);
  if (ub.size() != n) return SizeMessage("ub", ub.size(), 1, n, 1);
  if (A.cols() != n && m > 0) return SizeMessage("A", A.rows(), A.cols(), m, n);
  if (lbA.size() != m) return SizeMessage("lbA", lbA.size(), 1, m, 1);
  if (ubA.size() != m) return SizeMessage("ubA", ubA.size(), 1, m, 1);
  if (std::string message = NonFiniteMessage("H", H); !message.empty()) return message;
  if (std::string message = NonFiniteMessage("g", g); !message.empty()) return message;
  if (std::string message = NonFiniteMessage("A", A); !message.empty()) return message;
  const double scale = std::max(1.0, H.cwiseAbs().maxCoeff());
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i) {
      if (std::abs(H(i, j) - H(j, i)) > kSymmetryTolerance * scale) {
        std::ostringstream out;
        out << "QpProblem: H is not symmetric: H(" << i << ", " << j << ") = " << H(i, j)
            << " but H(" << j << ", " << i << ") = " << H(j, i);
        return out.str();
      }
    }
  }
  if (std::string message = BoundsMessage("lb", "ub", lb, ub); !message.empty()) return message;
  if (std::string message = BoundsMessage("lbA", "ubA", lbA, ubA); !message.empty()) {
    return message;
  }
  return "";
}

std::string_view ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max_iterations";
    case QpStatus::kNumericalError:
      return "numerical_error";
  }
  return "unknown";
}

void QpSolution::Resize(int num_variables, int num_constraints) {
  x.resize(num_variables);
  bound_multipliers.resize(num_variables);
  constraint_multipliers.resize(num_constraints);
}

}  // namespace rcmik
