#include "tests/support/ipopt_qp_solver.h"

#include <algorithm>
#include <cmath>

#include "IpIpoptApplication.hpp"
#include "IpSolveStatistics.hpp"
#include "IpTNLP.hpp"

namespace rcmik {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt treats |bound| >= 1e19 as "no bound".
constexpr double kIpoptInfinity = 1e20;

double ToIpopt(double bound) { return std::clamp(bound, -kIpoptInfinity, kIpoptInfinity); }

// The QP as an Ipopt TNLP: f = 1/2 x^T H x + g^T x, c(x) = A x.
class QpTnlp final : public Ipopt::TNLP {
 public:
  QpTnlp(const QpProblem& problem, QpSolution& solution) : problem_(problem), solution_(solution) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = problem_.num_variables();
    m = problem_.num_constraints();
    nnz_jac_g = n * m;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index j = 0; j < n; ++j) {
      x_l[j] = ToIpopt(problem_.lb(j));
      x_u[j] = ToIpopt(problem_.ub(j));
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = ToIpopt(problem_.lbA(i));
      g_u[i] = ToIpopt(problem_.ubA(i));
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x) {
      for (Index j = 0; j < n; ++j) x[j] = std::clamp(0.0, problem_.lb(j), problem_.ub(j));
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const Eigen::Map<const VectorX> xv(x, n);
    obj_value = 0.5 * xv.dot(problem_.H * xv) + problem_.g.dot(xv);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const Eigen::Map<const VectorX> xv(x, n);
    Eigen::Map<VectorX>(grad_f, n) = problem_.H * xv + problem_.g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const VectorX> xv(x, n);
    Eigen::Map<VectorX>(g, m) = problem_.A * xv;
    return true;
  }

  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    Index k = 0;
    for (Index i = 0; i < m; ++i) {
      for (Index j = 0; j < n; ++j, ++k) {
        if (values == nullptr) {
          iRow[k] = i;
          jCol[k] = j;
        } else {
          values[k] = problem_.A(i, j);
        }
      }
    }
    return true;
  }

  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j, ++k) {
        if (values == nullptr) {
          iRow[k] = i;
          jCol[k] = j;
        } else {
          values[k] = obj_factor * problem_.H(i, j);
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution_.x = Eigen::Map<const VectorX>(x, n);
    solution_.bound_multipliers =
        Eigen::Map<const VectorX>(z_U, n) - Eigen::Map<const VectorX>(z_L, n);
    solution_.constraint_multipliers = Eigen::Map<const VectorX>(lambda, m);
    solution_.objective = obj_value;
  }

 private:
  const QpProblem& problem_;
  QpSolution& solution_;
};

}  // namespace

struct IpoptQpSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

IpoptQpSolver::IpoptQpSolver(const Options& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::OptionsList> list = impl_->app->Options();
  list->SetStringValue("sb", "yes");
  list->SetIntegerValue("print_level", options_.print_level);
  list->SetNumericValue("constr_viol_tol", options_.constraint_violation_tolerance);
  list->SetIntegerValue("max_iter", options_.max_iterations);
  // "Acceptable" termination only at near-optimal points (defaults are loose).
  list->SetNumericValue("acceptable_tol", options_.acceptable_tolerance);
  list->SetNumericValue("acceptable_dual_inf_tol", options_.acceptable_tolerance);
  list->SetNumericValue("acceptable_constr_viol_tol", options_.acceptable_tolerance);
  list->SetNumericValue("acceptable_compl_inf_tol", options_.acceptable_tolerance);
  // Fixed variables (lb == ub) as equality rows, so their multipliers are returned.
  list->SetStringValue("fixed_variable_treatment", "make_constraint");
  // Exact problem: no bound relaxation, no automatic scaling, constant derivatives.
  list->SetNumericValue("bound_relax_factor", 0.0);
  list->SetStringValue("honor_original_bounds", "yes");
  list->SetStringValue("nlp_scaling_method", "none");
  list->SetStringValue("hessian_constant", "yes");
  list->SetStringValue("jac_c_constant", "yes");
  list->SetStringValue("jac_d_constant", "yes");
  list->SetStringValue("mu_strategy", "adaptive");
  const Ipopt::ApplicationReturnStatus status = impl_->app->Initialize();
  if (status != Ipopt::Solve_Succeeded) message_ = "Ipopt initialisation failed";
}

IpoptQpSolver::~IpoptQpSolver() = default;

void IpoptQpSolver::Setup(int, int) {}

QpStatus IpoptQpSolver::Solve(const QpProblem& problem, QpSolution& solution) {
  const int n = problem.num_variables();
  const int m = problem.num_constraints();
  solution.Resize(n, m);
  solution.x.setZero();
  solution.bound_multipliers.setZero();
  solution.constraint_multipliers.setZero();
  solution.iterations = 0;
  solution.objective = 0.0;
  solution.has_certificate = false;
  if (std::string invalid = problem.Validate(); !invalid.empty()) {
    message_ = invalid;
    const bool crossed = (problem.lb.size() == n && problem.ub.size() == n &&
                          (problem.lb.array() > problem.ub.array()).any()) ||
                         (problem.lbA.size() == m && problem.ubA.size() == m &&
                          (problem.lbA.array() > problem.ubA.array()).any());
    solution.status = crossed ? QpStatus::kInfeasible : QpStatus::kNumericalError;
    return solution.status;
  }
  // Tolerances on gradients and complementarity scale with the data magnitude.
  double scale = std::max({1.0, problem.H.cwiseAbs().maxCoeff(), problem.g.cwiseAbs().maxCoeff()});
  if (m > 0) scale = std::max(scale, problem.A.cwiseAbs().maxCoeff());
  Ipopt::SmartPtr<Ipopt::OptionsList> list = impl_->app->Options();
  list->SetNumericValue("tol", options_.tolerance * scale);
  list->SetNumericValue("dual_inf_tol", options_.dual_infeasibility_tolerance * scale);
  list->SetNumericValue("compl_inf_tol", options_.complementarity_tolerance * scale);
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new QpTnlp(problem, solution);
  const Ipopt::ApplicationReturnStatus status = impl_->app->OptimizeTNLP(tnlp);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> statistics = impl_->app->Statistics();
  if (Ipopt::IsValid(statistics)) solution.iterations = statistics->IterationCount();
  switch (status) {
    case Ipopt::Solve_Succeeded:
      solution.status = QpStatus::kOptimal;
      message_ = "optimal";
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      solution.status = QpStatus::kOptimal;
      message_ = "optimal (Ipopt: solved to acceptable level)";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      solution.status = QpStatus::kInfeasible;
      message_ = "infeasible (Ipopt: converged to a point of local infeasibility)";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
      solution.status = QpStatus::kMaxIterations;
      message_ = "Ipopt: maximum number of iterations exceeded";
      break;
    default:
      solution.status = QpStatus::kNumericalError;
      message_ = "Ipopt failed with return status " + std::to_string(static_cast<int>(status));
      break;
  }
  return solution.status;
}

}  // namespace rcmik
