// The seed of the next path point predicted from the last two solutions: a
// secant predictor, the predictor half of a predictor-corrector path
// following (Allgower & Georg, "Numerical Continuation Methods", ch. 2),
// whose corrector is the solver.
//
//   q_seed = q_k + P (q_k - q_{k-1}),   P = J^T (J J^T + eps I)^-1 J
//
// J stacks the Jacobians at q_k of the tasks that must be met (equality
// tasks with a finite tolerance: RCM, pose, ...). P keeps the task-space part
// of the last motion, which the path decides, and drops its null-space part,
// which the solver's own choice decides (damping, the objective): an
// extrapolated null-space motion keeps its momentum and drifts along the
// redundancy (docs/scenarios.md, "Seeding: predicted"). eps = kRelativeDamping
// times the mean diagonal of J J^T keeps P defined where J loses rank (the
// RCM's 3 rows have rank 2). The result is clamped to the joint limits.
#pragma once

#include <Eigen/Cholesky>

#include "rcmik/problems/ik_problem.h"

namespace rcmik {

class SeedPredictor {
 public:
  // Sized for `problem` (must outlive this object); allocates, Predict does not.
  explicit SeedPredictor(const IkProblem& problem);

  static constexpr double kRelativeDamping = 1e-9;

  // The trocar at q_k's point (a moving trocar); the problem's own before.
  void SetTrocar(const Vector3& p_trocar_B) { evaluation_.SetTrocar(p_trocar_B); }

  // Writes the predicted seed into `seed` (n). X_BEd_k is q_k's target;
  // q_prev is q_{k-1}. Where J is undefined at q_k (the shaft frames
  // coincide) or the prediction is not finite, the seed is q_k.
  void Predict(const Pose& X_BEd_k, const Eigen::Ref<const VectorX>& q_prev,
               const Eigen::Ref<const VectorX>& q_k, Eigen::Ref<VectorX> seed);

 private:
  IkEvaluation evaluation_;
  int rows_ = 0;
  MatrixX J_;    // rows_ x n
  MatrixX JJt_;  // rows_ x rows_
  Eigen::LLT<MatrixX> llt_;
  VectorX motion_, task_motion_;
};

}  // namespace rcmik
