#include "rcmik/solvers/nlp/ipopt_solver.h"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "IpIpoptApplication.hpp"
#include "IpSolveStatistics.hpp"
#include "IpTNLP.hpp"
#include "rcmik/kinematics/data.h"

namespace rcmik {
namespace {
// Ipopt treats |bound| >= 1e19 as no bound.
constexpr double kInfinity = 1e19;
// glibc malloc: keep freed memory instead of returning it to the kernel.
// MUMPS allocates and frees its workspace in every call (several per Ipopt
// iteration); with glibc's dynamic defaults each free trims the heap (brk)
// and the next call faults the pages in again, which measured about 2/3 of
// the wall time of a point (docs/nlp_solvers.md). Process-wide, set once:
// freed blocks up to kMallocTrim stay in the heap, blocks up to kMallocMmap
// come from the heap rather than mmap.
constexpr int kMallocMmap = 32 << 20;
constexpr int kMallocTrim = 64 << 20;
void KeepFreedMemory() {
  static const bool once = [] {
    mallopt(M_MMAP_THRESHOLD, kMallocMmap);
    mallopt(M_TRIM_THRESHOLD, kMallocTrim);
    return true;
  }();
  (void)once;
}
// Debian's Ipopt factorises with the sequential MUMPS, whose state is
// process-wide (two solves at once abort in DMUMPS_LOAD_INIT): every call
// into Ipopt (set-up, solve, the applications' end) takes this lock, so
// ipopt solvers in several threads run one at a time.
std::mutex& IpoptLock() {
  static std::mutex lock;
  return lock;
}
}  // namespace

class IpoptSolver::Tnlp final : public Ipopt::TNLP {
 public:
  Tnlp(IpoptSolver& solver, PointNlp& nlp)
      : solver_(solver),
        nlp_(nlp),
        exact_hessian_(solver.options_.hessian == IpoptOptions::Hessian::kDifferences) {
    const int n = nlp_.num_variables();
    H_.setZero(n, n);
    x_final.setZero(n);
    warm_z_L.setZero(n);
    warm_z_U.setZero(n);
    warm_lambda.setZero(nlp_.num_constraints());
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac_g = n * m;                                 // dense
    nnz_h_lag = exact_hessian_ ? n * (n + 1) / 2 : 0;  // dense lower triangle
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = std::max(nlp_.lower()[i], -kInfinity);
      x_u[i] = std::min(nlp_.upper()[i], kInfinity);
    }
    // Equalities g = 0, then inequalities g >= 0 (point_nlp.h).
    const int m_eq = nlp_.num_equalities();
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m_eq, 0.0);
    std::fill(g_u + m_eq, g_u + m, kInfinity);
    return true;
  }

  // x: the start; with warm_start_init_point, the multipliers of the last
  // solve that ended at an optimum (the previous path point), else zero
  // (Ipopt pushes bound multipliers to at least warm_start_mult_bound_push).
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (!init_x) return false;
    std::copy(nlp_.start().data(), nlp_.start().data() + n, x);
    if (init_z) {
      Eigen::Map<VectorX>(z_L, n) = warm_z_L;
      Eigen::Map<VectorX>(z_U, n) = warm_z_U;
    }
    if (init_lambda) Eigen::Map<VectorX>(lambda, m) = warm_lambda;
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

  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {  // structure: dense lower triangle, row by row
      for (Ipopt::Index i = 0, k = 0; i < n; ++i) {
        for (Ipopt::Index j = 0; j <= i; ++j, ++k) {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
      return true;
    }
    if (!nlp_.LagrangianHessian(x, obj_factor, lambda, H_)) return false;
    for (Ipopt::Index i = 0, k = 0; i < n; ++i) {
      for (Ipopt::Index j = 0; j <= i; ++j, ++k) values[k] = H_(i, j);
    }
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    if (warm_up_iterations >= 0) return iter < warm_up_iterations;  // WarmUp: no clock
    if (solver_.TimeBudgetExceeded()) {
      stopped_for_time = true;
      return false;
    }
    if (iter >= iteration_limit) {  // the point's iteration budget
      stopped_for_iterations = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_final = Eigen::Map<const VectorX>(x, n);
    has_solution = true;
    if (status == Ipopt::SUCCESS) {
      warm_z_L = Eigen::Map<const VectorX>(z_L, n);
      warm_z_U = Eigen::Map<const VectorX>(z_U, n);
      warm_lambda = Eigen::Map<const VectorX>(lambda, m);
    }
  }

  // Multipliers for the next warm start (zero until a solve succeeds).
  VectorX warm_z_L, warm_z_U, warm_lambda;

  VectorX x_final;
  bool has_solution = false;
  bool stopped_for_time = false;
  bool stopped_for_iterations = false;
  int iteration_limit = 0;  // Run: NlpSolverBase::backend_iterations()
  int iterations = 0;
  int warm_up_iterations = -1;  // >= 0: IpoptSolver::WarmUp's solve, stopped after as many

 private:
  IpoptSolver& solver_;
  PointNlp& nlp_;
  bool exact_hessian_;
  MatrixX H_;
};

// One IpoptApplication and its TNLP per point NLP (the full one, and the
// relaxed one on a stack with inequalities): ReOptimizeTNLP needs the same
// structure every time.
struct IpoptSolver::Instance {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<Tnlp> tnlp;
  bool initialised = false;
  bool optimised_once = false;  // then ReOptimizeTNLP reuses the algorithm objects
};

struct IpoptSolver::Impl {
  Instance full, relaxed;
};

IpoptSolver::IpoptSolver(const IpoptOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {}
IpoptSolver::~IpoptSolver() {
  const std::lock_guard<std::mutex> lock(IpoptLock());
  impl_.reset();  // the applications end their MUMPS instances
}

void IpoptSolver::SetupBackend() {
  const std::lock_guard<std::mutex> lock(IpoptLock());
  KeepFreedMemory();
  nlp_.Setup(mutable_evaluation());
  // Ipopt stops every solve with too few degrees of freedom otherwise.
  RequireJointsForEqualities(nlp_, "ipopt", "Ipopt needs at least as many joints");
  relaxed_nlp_.Setup(mutable_evaluation(), {}, NlpForm::kRelaxed);
  has_relaxed_ = nlp_.num_inequalities() > 0 && relaxed_nlp_.relaxes();
  SetupInstance(impl_->full, nlp_);
  impl_->relaxed = Instance();
  if (has_relaxed_) SetupInstance(impl_->relaxed, relaxed_nlp_);
}

void IpoptSolver::SetupInstance(Instance& instance, PointNlp& nlp) {
  instance.tnlp = new Tnlp(*this, nlp);
  instance.app = IpoptApplicationFactory();
  instance.optimised_once = false;
  Ipopt::OptionsList& o = *instance.app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  if (options_.hessian == IpoptOptions::Hessian::kLimitedMemory) {
    o.SetStringValue("hessian_approximation", "limited-memory");
    o.SetIntegerValue("limited_memory_max_history", options_.limited_memory_max_history);
  } else {
    o.SetStringValue("hessian_approximation", "exact");
  }
  o.SetStringValue("mu_strategy", options_.adaptive_mu ? "adaptive" : "monotone");
  o.SetNumericValue("mu_init", options_.mu_init);
  o.SetNumericValue("tol", options_.tol);
  o.SetNumericValue("constr_viol_tol", 1e-9);
  o.SetIntegerValue("acceptable_iter", 0);
  o.SetNumericValue("theta_max_fact", options_.theta_max_fact);
  // Keep the start: push it at most 1e-8 into the interior (default 1e-2).
  o.SetNumericValue("bound_push", 1e-8);
  o.SetNumericValue("bound_frac", 1e-8);
  // Each MUMPS call costs ~0.3 M instructions whatever the size (MUMPS 5.5's
  // per-call bookkeeping, docs/nlp_solvers.md): no refinement solve unless
  // the residual asks for one, and no least-squares multiplier estimate.
  o.SetIntegerValue("min_refinement_steps", 0);
  o.SetNumericValue("constr_mult_init_max", 0.0);
  if (options_.warm_start) {
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-8);
    o.SetNumericValue("warm_start_bound_frac", 1e-8);
    o.SetNumericValue("warm_start_slack_bound_push", 1e-8);
    o.SetNumericValue("warm_start_slack_bound_frac", 1e-8);
  }
  o.SetIntegerValue("max_iter", std::max(1, settings().max_iterations));
  // Not max_cpu_time: Ipopt 3.11 measures it from the IpoptData's creation,
  // which ReOptimizeTNLP keeps, so after the first solves every call would
  // end at once with Maximum_CpuTime_Exceeded. The budget is the wall clock
  // of IkSolver (max_time_ms), checked in intermediate_callback.
  o.SetNumericValue("max_cpu_time", 1e9);
  // "": no options file (Ipopt would read ./ipopt.opt otherwise).
  instance.initialised = instance.app->Initialize("") == Ipopt::Solve_Succeeded;
  if (instance.initialised) WarmUp(instance, nlp);
}

void IpoptSolver::WarmUp(Instance& instance, PointNlp& nlp) {
  // A point near the middle of the range (0 clamped into the limits), its own
  // tip pose as the target, started 1e-3 away so that Ipopt iterates.
  const Model& model = problem().model();
  const VectorX q = VectorX::Zero(model.num_joints())
                        .cwiseMax(model.lower_limits())
                        .cwiseMin(model.upper_limits());
  Data data(model);
  ForwardKinematics(model, data, q);
  const Pose X_BEd = data.X_BF[model.tip_frame()];
  const VectorX start =
      (q.array() + 1e-3).matrix().cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());
  if (!nlp.Reset(X_BEd, q, start)) return;  // e.g. no shaft there: skip it
  Tnlp& tnlp = *instance.tnlp;
  tnlp.warm_up_iterations = kWarmUpIterations;
  try {
    instance.app->OptimizeTNLP(GetRawPtr(instance.tnlp));
    instance.optimised_once = true;
  } catch (...) {
  }
  tnlp.warm_up_iterations = -1;
  // The first path point starts as without the warm-up: no multipliers.
  tnlp.warm_z_L.setZero();
  tnlp.warm_z_U.setZero();
  tnlp.warm_lambda.setZero();
}

bool IpoptSolver::FarFromFeasible(const Pose& X_BEd) {
  return nlp_.Reset(X_BEd, seed(), seed()) && nlp_.max_violation() > Restoration::kFarStart;
}

bool IpoptSolver::CanRetry() const { return impl_->full.initialised; }

PointNlp* IpoptSolver::RelaxedNlp() { return has_relaxed_ ? &relaxed_nlp_ : nullptr; }

void IpoptSolver::RunBackend(const Pose& X_BEd, SolveResult& result) {
  Run(impl_->full, nlp_, X_BEd, result);
}

void IpoptSolver::RunRelaxed(const Pose& X_BEd, SolveResult& result) {
  Run(impl_->relaxed, relaxed_nlp_, X_BEd, result);
}

void IpoptSolver::Run(Instance& instance, PointNlp& nlp, const Pose& X_BEd, SolveResult& result) {
  result.message = "";
  if (!instance.initialised) {
    result.status = SolveStatus::kNumericalError;
    result.message = "Ipopt could not be initialised";
    return;
  }
  if (!StartNlp(nlp, X_BEd, result)) return;
  Tnlp& tnlp = *instance.tnlp;
  tnlp.has_solution = false;
  tnlp.stopped_for_time = false;
  tnlp.stopped_for_iterations = false;
  tnlp.iteration_limit = backend_iterations();
  tnlp.iterations = 0;
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  try {
    // Waiting for another thread's solve counts against this one's clock.
    const std::lock_guard<std::mutex> lock(IpoptLock());
    // The same TNLP with the same structure every time (Ipopt's condition
    // for ReOptimizeTNLP, which keeps the algorithm and MUMPS objects).
    const Ipopt::SmartPtr<Ipopt::TNLP> tnlp_ptr = GetRawPtr(instance.tnlp);
    status = instance.optimised_once ? instance.app->ReOptimizeTNLP(tnlp_ptr)
                                     : instance.app->OptimizeTNLP(tnlp_ptr);
    instance.optimised_once = true;
  } catch (...) {
    status = Ipopt::NonIpopt_Exception_Thrown;
  }
  result.iterations = tnlp.iterations;
  if (tnlp.has_solution && tnlp.x_final.allFinite()) result.q = tnlp.x_final;
  // The full NLP: every task and constraint met; the relaxed one: its rows.
  const bool reached =
      nlp.Evaluate(result.q.data()) && (&nlp == &nlp_ ? nlp.Converged() : nlp.ConstraintsMet());
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found:
    case Ipopt::Search_Direction_Becomes_Too_Small:
      Finished(reached, "Ipopt stopped at a point that violates a task or constraint of the stack",
               result);
      return;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
      result.status = SolveStatus::kInfeasible;
      result.message = "Ipopt: the stack's constraints are locally infeasible";
      return;
    case Ipopt::Maximum_Iterations_Exceeded:
      result.status = SolveStatus::kMaxIterations;
      return;
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::User_Requested_Stop:
      result.status =
          tnlp.stopped_for_iterations ? SolveStatus::kMaxIterations : SolveStatus::kTimeBudget;
      return;
    default:
      result.status = SolveStatus::kNumericalError;
      result.message = "Ipopt failed (diverging iterates, invalid numbers or an internal error)";
      return;
  }
}

}  // namespace rcmik
