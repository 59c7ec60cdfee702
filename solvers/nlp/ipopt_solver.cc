#include "solvers/nlp/ipopt_solver.h"

#include <algorithm>
#include <cmath>

#include "IpIpoptApplication.hpp"
#include "IpSolveStatistics.hpp"
#include "IpTNLP.hpp"

namespace rcmik {
namespace {
// Ipopt treats |bound| >= 1e19 as no bound.
constexpr double kInfinity = 1e19;
// Largest constraint violation (rad, m) of a start Ipopt is given directly.
constexpr double kFarStart = 1e-2;
}  // namespace

class IpoptSolver::Tnlp final : public Ipopt::TNLP {
 public:
  explicit Tnlp(IpoptSolver& solver) : solver_(solver), nlp_(solver.nlp_) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac_g = n * m;  // dense
    nnz_h_lag = 0;      // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = std::max(nlp_.lower()[i], -kInfinity);
      x_u[i] = std::min(nlp_.upper()[i], kInfinity);
    }
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    std::copy(nlp_.start().data(), nlp_.start().data() + n, x);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    if (!nlp_.Evaluate(x)) return false;
    obj_value = nlp_.objective();
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    if (!nlp_.Evaluate(x)) return false;
    Eigen::Map<VectorX>(grad_f, n) = nlp_.gradient();
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    if (!nlp_.Evaluate(x)) return false;
    Eigen::Map<VectorX>(g, m) = nlp_.constraints();
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {  // structure: dense, row-major
      for (Ipopt::Index i = 0, k = 0; i < m; ++i) {
        for (Ipopt::Index j = 0; j < n; ++j, ++k) {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
      return true;
    }
    if (!nlp_.Evaluate(x)) return false;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        values, m, n) = nlp_.constraint_jacobian();
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    if (solver_.TimeBudgetExceeded()) {
      stopped_for_time = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_final = Eigen::Map<const VectorX>(x, n);
    has_solution = true;
  }

  VectorX x_final;
  bool has_solution = false;
  bool stopped_for_time = false;
  int iterations = 0;

 private:
  IpoptSolver& solver_;
  PointNlp& nlp_;
};

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<Tnlp> tnlp;
  bool initialised = false;
};

IpoptSolver::IpoptSolver() : impl_(std::make_unique<Impl>()) {}
IpoptSolver::~IpoptSolver() = default;

void IpoptSolver::DoSetup() {
  nlp_.Setup(mutable_problem());
  step_.Setup(problem());
  restoration_.Setup(mutable_problem());
  seed_.setZero(nlp_.num_variables());
  impl_->tnlp = new Tnlp(*this);
  impl_->tnlp->x_final.setZero(nlp_.num_variables());
  impl_->app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("hessian_approximation", "limited-memory");
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetNumericValue("tol", 1e-8);
  o.SetNumericValue("constr_viol_tol", 1e-9);
  o.SetIntegerValue("acceptable_iter", 0);
  o.SetNumericValue("bound_push", 1e-8);
  o.SetNumericValue("bound_frac", 1e-8);
  o.SetIntegerValue("max_iter", std::max(1, settings().max_iterations));
  o.SetNumericValue("max_cpu_time", std::max(1e-3, 1e-3 * settings().max_time_ms));
  impl_->initialised = impl_->app->Initialize() == Ipopt::Solve_Succeeded;
}

void IpoptSolver::DoSolve(const Pose& X_BEd, SolveResult& result) {
  seed_ = result.q;
  // A start far from feasible costs Ipopt its whole budget (it spends it in
  // its own restoration phase): restore it first with the cheap LM.
  if (nlp_.Reset(X_BEd, seed_, seed_) && nlp_.max_violation() > kFarStart) {
    int iterations = 0;
    if (restoration_.Run(X_BEd, result.q, iterations, [this] { return TimeBudgetExceeded(); })) {
      restoration_.SolveFromRestored(
          result, [&](SolveResult& r) { RunNlp(X_BEd, r); }, iterations);
      return;
    }
    result.q = seed_;
  }
  RunNlp(X_BEd, result);
  if (result.status == SolveStatus::kConverged || TimeBudgetExceeded() || !impl_->initialised) {
    return;
  }
  // Restoration (solvers/nlp/point_nlp.h), then again from the restored point.
  restoration_.RetryFromRestoredSeed(
      X_BEd, seed_, result, [&](SolveResult& r) { RunNlp(X_BEd, r); },
      [this] { return TimeBudgetExceeded(); });
}

void IpoptSolver::RunNlp(const Pose& X_BEd, SolveResult& result) {
  result.message = "";
  if (!impl_->initialised) {
    result.status = SolveStatus::kNumericalError;
    result.message = "Ipopt could not be initialised";
    return;
  }
  if (!nlp_.Reset(X_BEd, seed_, result.q)) {
    result.status = SolveStatus::kNumericalError;
    result.message = "the seed cannot be evaluated (non-finite values or an undefined RCM)";
    return;
  }
  if (nlp_.Converged() && !nlp_.manipulability_on() && nlp_.start() == nlp_.seed()) {
    result.status = SolveStatus::kConverged;  // the seed is the minimiser of |q - seed|^2
    return;
  }
  Tnlp& tnlp = *impl_->tnlp;
  tnlp.has_solution = false;
  tnlp.stopped_for_time = false;
  tnlp.iterations = 0;
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  try {
    status = impl_->app->OptimizeTNLP(impl_->tnlp);
  } catch (...) {
    status = Ipopt::NonIpopt_Exception_Thrown;
  }
  result.iterations = tnlp.iterations;
  if (tnlp.has_solution && tnlp.x_final.allFinite()) result.q = tnlp.x_final;
  const bool reached = nlp_.Evaluate(result.q.data()) && nlp_.Converged();
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found:
    case Ipopt::Search_Direction_Becomes_Too_Small:
      if (reached) {
        result.status = SolveStatus::kConverged;
      } else {
        result.status = SolveStatus::kInfeasible;
        result.message = "Ipopt stopped at a point that violates the pose or RCM constraints";
      }
      return;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
      result.status = SolveStatus::kInfeasible;
      result.message = "Ipopt: the pose and RCM constraints are locally infeasible";
      return;
    case Ipopt::Maximum_Iterations_Exceeded:
      result.status = SolveStatus::kMaxIterations;
      return;
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::User_Requested_Stop:
      result.status = SolveStatus::kTimeBudget;
      return;
    default:
      result.status = SolveStatus::kNumericalError;
      result.message = "Ipopt failed (diverging iterates, invalid numbers or an internal error)";
      return;
  }
}

StepStatus IpoptSolver::DoStep(Eigen::Ref<VectorX> qdot) { return step_.Compute(problem(), qdot); }

}  // namespace rcmik
