// `ceres`: the path point as a bounded nonlinear least-squares problem
// built from the task stack (IkProblem::stack()), solved with Ceres'
// trust-region Levenberg-Marquardt (DENSE_QR).
//
//   min_q  1/2 |r(q)|^2,  q^- <= q <= q^+  (parameter bounds), with
//   r = [ sqrt(K_t) c_t(q)                  every equality task t of every
//                                           level (weight K_t), soft ones
//                                           (posture) alike; the RCM as its
//                                           3-row residual p_trocar - p_rcm
//         sqrt(K_t) (c_ref - c_o(q))  1     every objective o (c = log m)
//         sqrt(K_d2) (q - seed)       n     damping toward the seed ]
//
// On the paper's stack: sqrt(K_t1) (p_trocar - p_rcm) (3), sqrt(K_t2) e (6),
// sqrt(K_t3) (log m_ref - log m) (1), the damping (n).
//
// No priorities (the levels are one weighted least-squares problem) and no
// general inequalities: CheckStack refuses a stack with an inequality task
// or constraint other than joint_limits (which are the parameter bounds),
// naming it, at Setup.
//
// Objective residual: the paper's own least-squares form of the
// manipulability task (eq. 13 / 21: weight K_t3, target b_3 = K_r3 m),
// written for the configuration instead of the velocity and on log m like
// the differential solvers' row (rcmik/problems/ik_problem.h): m_ref = K_r3 m(seed)
// (the task's gain; with a floor of 0.1 so that a singular seed still has a
// target), fixed during the solve. Its pull on the equality rows is K_t3
// log(m_ref / m) |grad m| / m, scale-free; with m_ref - m (before) it grew
// with m^2 and kept the pose and RCM errors near 1e-4 on the 12-joint iiwa
// (m ~ 3). The damping uses the scenario's K_d2 (1e-9): it only fixes the
// self-motion when there is no objective. Where the minimum misses the
// tolerances (the pull's or the damping's compromise, K_d2 |q - seed| /
// sigma^2, which tolerances near 1e-10 do not allow), a correction solve
// of the equality rows alone, damped toward that minimum, follows from it
// (RunBackend); an unreachable target ends there as kInfeasible.
//
// Joint limits: parameter bounds, which Ceres enforces by clamping each
// step; at a limit that the descent points out of, LM then stalls with
// ever smaller steps. Such a joint is held (a SubsetManifold) and the solve
// restarts (MinimiseWithinLimits).
//
// Globalisation as for the other NLP backends (rcmik/solvers/nlp/nlp_solver_base.h):
// a seed further than Restoration::kFarStart from feasible is restored
// first; on failure from the seed, the restoration, then the least squares
// again from the restored point (kFallback if that does not converge).
//
// Termination -> SolveStatus: CONVERGENCE, USER_SUCCESS (StopWhenReached):
// kConverged at a point within the tolerances, else kInfeasible;
// NO_CONVERGENCE (the iteration or time budget): kMaxIterations /
// kTimeBudget, also at a point within the tolerances; otherwise
// kNumericalError.
//
// The tasks are soft: an unreachable target ends at a least-squares
// minimum with a residual, reported as kInfeasible. All Jacobians are
// analytic (a ceres::CostFunction subclass, no automatic differentiation).
#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include "rcmik/solvers/nlp/nlp_solver_base.h"

namespace ceres {
class Manifold;
class Problem;
}  // namespace ceres

namespace rcmik {

class CeresSolver final : public NlpSolverBase {
 public:
  CeresSolver();
  ~CeresSolver() override;
  std::string_view name() const override { return "ceres"; }
  // Refuses inequality tasks and constraints other than joint_limits.
  std::string CheckStack(const Stack& stack) const override;

  class Residual;  // the ceres::CostFunction (ceres_solver.cc)

 protected:
  void SetupBackend() override;
  // Starts the point's clock and fixes the objectives' targets at the seed.
  void BeginPoint(const Pose& X_BEd) override;
  bool FarFromFeasible(const Pose& X_BEd) override;
  // One least-squares solve from result.q (damped toward seed()).
  void RunBackend(const Pose& X_BEd, SolveResult& result) override;

 private:
  // How one ceres::Solve ended: CONVERGENCE or USER_SUCCESS (kSettled),
  // NO_CONVERGENCE by the time or the iteration budget, or a failure.
  // kAtLimit: stopped because a joint not held reached a limit that the
  // descent points out of (StopWhenReached).
  enum class Outcome { kSettled, kAtLimit, kTimeBudget, kIterationBudget, kFailed };
  // One ceres::Solve from result.q with the residual as last Reset, within
  // what is left of the point's budgets; adds its iterations to
  // result.iterations and leaves its q in result.q.
  Outcome Minimise(const Pose& X_BEd, bool optimise, SolveResult& result);
  // Minimise with the active limits held: a joint at a limit whose descent
  // points out of it is held there (a SubsetManifold) and the solve restarts
  // from where it stopped. Never returns kAtLimit.
  Outcome MinimiseWithinLimits(const Pose& X_BEd, bool optimise, SolveResult& result);
  // Whether a joint of q_ that is not held sits at a limit with the cost's
  // descent direction pointing out of it; with `hold`, holds every such joint
  // (never all n). Evaluates the residual's Jacobian only when a free joint
  // is at a limit.
  bool PushesOutOfLimits(bool hold);
  void ApplyHeld();  // held_ -> the parameter block's manifold
  void ReleaseHeld();

  std::chrono::steady_clock::time_point solve_start_;

  std::unique_ptr<Residual> residual_;
  // The held joints' SubsetManifold (not owned by the Problem; declared
  // before it so that it outlives it).
  std::unique_ptr<ceres::Manifold> held_manifold_;
  std::unique_ptr<ceres::Problem> ceres_problem_;
  VectorX q_;              // the parameter block (its address is registered with Ceres)
  VectorX r_buf_, g_buf_;  // PushesOutOfLimits: residual, gradient J^T r
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J_buf_;
  Eigen::Array<bool, Eigen::Dynamic, 1> held_;
  // Joints whose limits coincide (lower == upper): held always, with no
  // bounds (Ceres refuses a box of zero width, and the solve failed).
  Eigen::Array<bool, Eigen::Dynamic, 1> fixed_;
  std::vector<int> held_indices_;
};

}  // namespace rcmik
