// Two pieces of every solver family that solve a point from a seed without
// an objective (issue 12 item 8): the Levenberg-Marquardt restoration of the
// stack's hard rows, and the linearised step of IkSolver::Step for solvers
// that solve a whole point at once.
//
// The rows are those of the problem's stack (IkProblem::stack()):
//   - every equality task with a finite tolerance (the ones that block
//     convergence: the RCM, the pose and its variants) drives c(q) to 0; the
//     RCM as its full 3-row residual p_trocar - p_rcm with Jacobian -J_rcm
//     (RcmTask::State): least squares needs no LICQ, and the residual's norm
//     is e_rcm whatever the shaft direction (the NLP's 2-row projection is
//     exact only near its frozen basis, rcmik/solvers/nlp/point_nlp.h);
//   - the Restoration alone: every inequality task and constraint other
//     than the joint limits as the hinge min(c(q), 0) (zero where c >= 0, so
//     only a violated row pulls; the cost stays C^1);
//   - soft equalities (posture: infinite tolerance) and objectives are left
//     out: a restored point is feasible, not optimal.
// The joint limits are held by the Restoration's bounded step
// (Restoration::BoundedStep) and by the velocity bounds of LinearisedStep.
// On the paper's stack the rows are the pose (6) and the RCM (3) residuals,
// the restoration and step of the NLP backends before the stack.
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>
#include <vector>

#include "rcmik/problems/ik_problem.h"
#include "rcmik/solvers/solver.h"

namespace rcmik {

// The restoration (Levenberg-Marquardt on the stack's hard rows, above)
// and, as its use by the NLP backends, the fallback of a failed point.
//
// Globalisation of the NLP backends (rcmik/solvers/nlp/nlp_solver_base.h): if a
// backend fails from the seed, Run restores from the seed and the backend
// solves again from the restored point; if that second solve fails, the
// restored point itself is returned with status kFallback.
// tracking.cc's StartConfiguration, start_search.cc (SearchStart) and the
// global solvers run it as an IK of its own.
class Restoration {
 public:
  // Sizes everything for `problem` and its stack (must outlive this object).
  void Setup(IkEvaluation& problem);
  // Minimises (1/2)|r(q)|^2 over the rows above from q (updated in place)
  // until IkEvaluation::Converged, min(kMaxIterations, max_iterations) LM
  // iterations, a stall, or out_of_time() returns true. Returns true if
  // converged; `iterations` counts the LM iterations.
  template <typename OutOfTime>
  bool Run(const Pose& X_BEd, VectorX& q, int& iterations, const OutOfTime& out_of_time,
           int max_iterations = kMaxIterations) {
    iterations = 0;
    if (!Begin(X_BEd, q)) return false;
    const int cap = std::min(kMaxIterations, max_iterations);
    while (!converged_ && iterations < cap && !out_of_time()) {
      ++iterations;
      if (!Iterate(X_BEd, q)) break;
    }
    return converged_;
  }
  static constexpr int kMaxIterations = 500;
  // Largest violation (rad, m) of a seed that a backend is given directly; a
  // seed further from feasible is restored first (`ipopt`, `ceres`).
  static constexpr double kFarStart = 1e-2;

  // The largest violation of the rows above at the problem's last
  // Evaluate: the largest |r_i| (a hinge row: -c_i of a violated
  // inequality). Infinite if a row is undefined there.
  double Violation() const;

  // The fallback of every NLP backend after a failed first attempt (in
  // `result`): restore from `seed`, then solve(result, spent) from the
  // restored point (SolveFromRestored: kConverged only if that solve
  // converged, else the restored point as kFallback), within max_iterations
  // for all of them. If the restoration fails, the first attempt stands.
  template <typename Solve, typename OutOfTime>
  void RetryFromRestoredSeed(const Pose& X_BEd, const VectorX& seed, SolveResult& result,
                             const Solve& solve, const OutOfTime& out_of_time, int max_iterations) {
    first_q_ = result.q;
    const SolveStatus first_status = result.status;
    const char* first_message = result.message;
    const int first_iterations = result.iterations;
    result.q = seed;
    int iterations = 0;
    if (!Run(X_BEd, result.q, iterations, out_of_time, max_iterations - first_iterations)) {
      result.q = first_q_;
      result.status = first_status;
      result.message = first_message;
      result.iterations = first_iterations + iterations;
      return;
    }
    SolveFromRestored(result, solve, first_iterations + iterations);
  }

  // solve(result, earlier_iterations) from the restored point in result.q
  // (it sets result.iterations to those and its own); if that does not converge, the
  // restored point itself is returned as kFallback (it meets the
  // tolerances; IkSolver::Solve re-checks them by forward kinematics) with
  // the backend's own status in `message` (FallbackMessage).
  template <typename Solve>
  void SolveFromRestored(SolveResult& result, const Solve& solve, int earlier_iterations) {
    restored_q_ = result.q;
    solve(result, earlier_iterations);
    if (result.status != SolveStatus::kConverged) {
      // The clock that ended that solve decided this point (a fallback is
      // not a time_budget status, which IkSolver::Solve would mark).
      if (result.status == SolveStatus::kTimeBudget) result.clock_cut = true;
      result.message = FallbackMessage(result.status);
      result.q = restored_q_;
      result.status = SolveStatus::kFallback;
    }
  }
  // Static text for a kFallback point: how the backend's own solve from the
  // restored point ended (`backend`, any status but kConverged).
  static const char* FallbackMessage(SolveStatus backend);

 private:
  bool Begin(const Pose& X_BEd, const VectorX& q);
  bool Iterate(const Pose& X_BEd, VectorX& q);  // false on a stall
  // dq_: the LM step at lambda_ with the joints that sit at a limit and whose
  // step points out of it held (their rows and columns of the normal
  // equations replaced by the identity). Clamping such a step instead stalls
  // at the limit while the free joints could still reduce the residual.
  void BoundedStep(const VectorX& q);
  bool Residual(const Pose& X_BEd, const VectorX& q, bool with_jacobian);

  IkEvaluation* problem_ = nullptr;
  MatrixX J_, H_, JtJ_;
  VectorX r_, g_, g_held_, dq_, q_try_;
  Eigen::Array<bool, Eigen::Dynamic, 1> held_;
  VectorX first_q_, restored_q_;  // RetryFromRestoredSeed / SolveFromRestored
  Eigen::LDLT<MatrixX> ldlt_;
  double cost_ = 0.0, lambda_ = 1e-3;
  bool converged_ = false;
};

// One control cycle for the solvers that solve a whole point at once
// (IkSolver::Step of the NLP backends and the global solvers). DoStep sees
// the problem evaluated at the current q but neither q nor the target, so
// it cannot run a full solve; it returns the first step of the restoration
// with the objective off instead: the damped minimum-norm solution of the
// linearised hard equality rows (above), qdot = A^T (A A^T + K_d1 I)^-1 b
// with A = dc/dq and b = -gain c per task (the RCM: c = p_trocar - p_rcm,
// A = -J_rcm, gain K_r1), clamped to the velocity bounds. The stack's
// inequality rows (but the joint limits) are velocity dampers
// dc/dq qdot >= -gain c, as in hqp, held exactly: the least squares above
// with every damper the step violates as an equality constraint at its
// bound (LinearisedStep::HoldDampers), until the step keeps them all; the
// clamp to the velocity bounds comes after it.
class LinearisedStep {
 public:
  void Setup(const IkEvaluation& problem);
  StepStatus Compute(const IkEvaluation& problem, Eigen::Ref<VectorX> qdot);

 private:
  bool Solve(const IkEvaluation& problem, Eigen::Ref<VectorX> qdot);  // the formula above
  // qdot of Solve corrected to keep every damper (restoration.cc).
  bool HoldDampers(const IkEvaluation& problem, Eigen::Ref<VectorX> qdot);

  MatrixX A_, G_, gram_;  // G_, h_: the inequality rows
  VectorX b_, h_, y_;
  Eigen::Array<bool, Eigen::Dynamic, 1> inequality_, active_;
  Eigen::LLT<MatrixX> llt_;
  MatrixX H_, HinvGt_, schur_;  // HoldDampers
  VectorX mu_, qdot_free_;
  Eigen::LLT<MatrixX> H_llt_, schur_llt_;
};

}  // namespace rcmik
