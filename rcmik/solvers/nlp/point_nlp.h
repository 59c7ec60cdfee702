// The one nonlinear program of a path point, shared by the NLP backends
// `ipopt` and `nlopt` (`ceres` takes the same stack as residuals:
// ceres_solver.h). It is built from the problem's task stack
// (IkProblem::stack(), rcmik/problems/stack.h):
//
//   min_q   f(q)
//   s.t.    c_t(q) = 0     every equality task t of every level with a finite
//                          tolerance (the RCM, the pose and its variants)
//           c_t(q) >= 0    every inequality task of every level and every
//                          constraint (e.g. a distance), except joint_limits
//           q^- <= q <= q^+  (joint limits as variable bounds; a
//                          joint_limits task states the same bounds)
//
//   f(q) = sum_o -w_o c_o(q) + (w_reg / 2) |q - seed|^2 + sum_s (w_s / 2) |c_s(q)|^2
//                                                  with objectives o (eq. 9)
//   f(q) = (1 / 2) |q - seed|^2 + sum_s (w_s / 2) |c_s(q)|^2     without
//
// o: the objective tasks (manipulability: c_o = log m, so -w_o log m, the
// exact Yoshikawa index of eq. 8 with its analytic gradient), maximised with
// w_o = w_m K_t / K_t3, the task's weight relative to the paper's (the
// settings' K_t3), so that the paper's stack gives exactly -w_m log m;
// s: the soft equalities (equality tasks with an infinite tolerance: the
// posture), weighted by their task weight w_s.
//
// Rows one task implies are left out: a `position` task's where an `axis`
// or `pose` task is also a constraint (the axis task's rows hold the
// position's), an `axis` task's where a `pose` task is; repeated rows would
// make the constraint Jacobian rank-deficient and count against the joints
// (num_equalities()). The convergence test still checks every task.
//
// No priorities: every equality of every level is a constraint, so levels
// that conflict (a pose the RCM does not allow) make the NLP infeasible,
// which the backend reports (kInfeasible, or a budget status); the strict
// solvers (hqp) are the ones that trade a lower level for a higher one. On
// a stack with inequalities such a point is solved again in the relaxed
// form below (nlp_solver_base.h step 4), which keeps them.
//
// RCM rows: the residual p_trocar - p_rcm is always orthogonal to the shaft
// direction s, so its 3 x n Jacobian has rank 2 at best; as three equality
// rows it would violate LICQ (Ipopt must regularise, SLSQP's LSQ subproblem
// becomes singular). The RCM task's rows are its components along U = [u1 u2],
// two unit vectors orthogonal to s; PointNlp freezes U at the shaft direction
// of the start (the rows of RcmTask::FreezeBasis, applied to the problem's
// RcmTask::State, so that the problem's own rows and its convergence check
// keep the true e_rcm). Since the residual
// is orthogonal to s, U^T r = 0 implies r is parallel to s0 and orthogonal
// to s, i.e. r = 0 as long as s stays within 90 degrees of s0; U is constant
// during a solve, so the Jacobian -U^T J_rcm is exact.
//
// Weights (NlpWeights): w_m = 1 and w_reg = 0.01 by default. -log m is
// scale-free (grad = -grad m / m, as the differential solvers' log-m row):
// with -m the objective's scale was m itself (0.3-0.9 on KC-1/KC-2, ~3 on
// the 12-joint iiwa), so the same w_reg weighed differently on each chain.
// w_reg = 0.01 keeps the problem bounded and the Hessian of the objective
// positive along the self-motion directions far from the seed, while the
// pull toward the seed is small next to |grad log m| (about 0.3-3 per rad)
// so that the optimum moves along the self-motion manifold to a high m.
// These are rcmik-internal constants, not scenario keys.
//
// The relaxed form (NlpForm::kRelaxed), for a point where the constraints
// keep the pose from being reached (the NLP above is then infeasible):
//
//   min_q   sum_r (1/2) |c_r(q)|^2 + (w_relaxed / 2) |q - seed|^2 + soft terms
//   s.t.    the equalities of the highest level that has one (the RCM on the
//           paper's stack), every inequality and constraint, the joint limits
//
// r: the equality tasks of the lower levels (the pose), now least squares
// in their own units (rad, m), as hqp's lower level is; no objective (the
// manipulability is off: the point is not an optimum of the paper's
// problem). A stack whose equalities all sit on one level has nothing to
// relax (relaxes() is false). nlp_solver_base.h says when it is solved.
//
// Globalisation: rcmik/solvers/nlp/nlp_solver_base.h (the Restoration of
// rcmik/solvers/restoration.h, then the NLP again from the restored point).
//
// Evaluations are cached: f, grad f, c and its Jacobian at the same q cost
// one IkEvaluation::Evaluate.
#pragma once

#include <vector>

#include "rcmik/solvers/restoration.h"
#include "rcmik/solvers/solver.h"

namespace rcmik {

struct NlpWeights {
  double w_m = 1.0;     // weight of -log m(q) (the paper's K_t3), objectives on
  double w_reg = 1e-2;  // weight of (1/2)|q - seed|^2, objectives on
  // Weight of (1/2)|q - seed|^2 in the relaxed form: it only picks a point
  // along the least-squares minimisers' self-motion; small next to the
  // relaxed rows' |J^T c| (a residual of 1e-3 m pulls ~1e-3 per rad).
  double w_relaxed = 1e-6;
};

// Which program PointNlp builds (point_nlp.h above).
enum class NlpForm { kFull, kRelaxed };

class PointNlp {
 public:
  // Sizes everything for `problem` and its stack (which must outlive this
  // object).
  void Setup(IkEvaluation& problem, const NlpWeights& weights = {}, NlpForm form = NlpForm::kFull);

  // Starts a new point: target, seed (the centre of the regularisation) and
  // start (where the iteration starts; both n values inside the limits).
  // Evaluates at start to freeze the RCM projection U. Returns false if start
  // cannot be evaluated (non-finite values, coinciding shaft frames, a task
  // undefined there).
  bool Reset(const Pose& X_BEd, const Eigen::Ref<const VectorX>& seed,
             const Eigen::Ref<const VectorX>& start);

  int num_variables() const { return n_; }
  // Constraint rows: the equalities first, then the inequalities.
  int num_constraints() const { return m_eq_ + m_in_; }
  int num_equalities() const { return m_eq_; }
  int num_inequalities() const { return m_in_; }
  const VectorX& lower() const { return lower_; }
  const VectorX& upper() const { return upper_; }
  const VectorX& seed() const { return seed_; }
  const VectorX& start() const { return start_; }
  const Pose& target() const { return X_BEd_; }
  // The objective has terms besides |q - seed|^2 (an objective task or a
  // soft equality): the seed is then not the minimiser at a feasible seed.
  bool optimising() const { return optimising_; }
  // kRelaxed: some equality task is a least-squares term (a lower level's).
  bool relaxes() const { return !relaxed_.empty(); }

  // Every constraint row of this NLP (its equalities and inequalities) under
  // its task's tolerance at the last Evaluate, every task defined there; in
  // the relaxed form the relaxed rows are not checked.
  bool ConstraintsMet() const;
  // Every inequality row (the stack's inequality tasks and constraints)
  // under its tolerance at the last Evaluate.
  bool InequalitiesMet() const;

  // Evaluates at q (n values) unless q is the cached point. Returns false if
  // the values are not finite or a task is undefined at q.
  bool Evaluate(const double* q);

  // Results at the last Evaluate.
  double objective() const { return f_; }
  const VectorX& gradient() const { return grad_; }           // n
  const VectorX& constraints() const { return c_; }           // m: equalities, inequalities
  const MatrixX& constraint_jacobian() const { return Jc_; }  // m x n
  // max |c_eq| and max(0, -c_in).
  double max_violation() const;
  double manipulability() const { return problem_->manipulability(); }

  // Every task and constraint of the stack under its tolerance at the last
  // Evaluate (IkEvaluation::Converged).
  bool Converged() const { return valid_ && problem_->Converged(); }

  // Gradient of the Lagrangian sigma f + lambda^T c at q (analytic first
  // derivatives): sigma grad f + Jc^T lambda. False if q cannot be evaluated.
  bool LagrangianGradient(const double* q, double sigma, const double* lambda, VectorX& out);

  // Hessian of the Lagrangian at q by forward differences of its analytic
  // gradient (n + 1 evaluations, step kHessianStep ~ sqrt(machine epsilon),
  // error O(h) ~ 1e-7 relative), symmetrised. The
  // kinematics layer has no second derivatives of m(q), Log6 or p_rcm(q)
  // (the Hessian of m needs third derivatives of the forward kinematics), so
  // this is how `ipopt` gets the Newton Hessian (ipopt_solver.h). Leaves the
  // NLP evaluated at q. False if a perturbed point cannot be evaluated.
  bool LagrangianHessian(const double* q, double sigma, const double* lambda, MatrixX& H);
  static constexpr double kHessianStep = 1e-7;

 private:
  // One stack task's place in the NLP.
  struct Term {
    int level = -1;  // -1: a constraint
    int index = 0;   // within its level / the constraints
    int row = 0;     // first row in c (constraints) or 0 (objective terms)
    int rows = 0;
    double weight = 0.0;     // objective terms: w_o or w_s
    double tolerance = 0.0;  // the stack task's (constraint rows)
    // The RCM task: its rows U^T (p_trocar - p_rcm), -U^T J_rcm in the basis
    // U frozen at Reset, from the problem's RcmTask::State (the rows of
    // RcmTask::FreezeBasis without a second ComputeRcm, and the problem's
    // own RCM rows, and so its convergence check, keep the current basis).
    bool rcm = false;
    Eigen::Matrix<double, 3, 2> U = Eigen::Matrix<double, 3, 2>::Zero();
    bool paper_manipulability = false;  // the "manipulability" task (6 x n m)
  };
  const IkEvaluation::TaskRows& RowsOf(const Term& t) const;
  bool Met(const std::vector<Term>& terms) const;

  IkEvaluation* problem_ = nullptr;
  NlpWeights weights_;
  bool optimising_ = false;
  int n_ = 0, m_eq_ = 0, m_in_ = 0;
  std::vector<Term> equalities_, inequalities_, objectives_, soft_;
  std::vector<Term> relaxed_;  // kRelaxed: the equalities in least squares
  Pose X_BEd_ = Pose::Identity();
  VectorX seed_, start_, lower_, upper_;
  VectorX q_cached_;
  bool cached_ = false, valid_ = false;
  double f_ = 0.0;
  VectorX grad_, c_;
  MatrixX Jc_;
  VectorX q_step_, grad_plus_, grad_minus_;  // LagrangianHessian: q + h e_j, grad L there, at q
};

}  // namespace rcmik
