// A secant (BFGS) model B of the negative Hessian of a function f that phase
// 2 maximises (the weighted sum of the stack's objectives, log m: eq. 13),
// learnt from the gradients at the points the optimisation steps through.
//
// For each pair of consecutive points, s = q_k+1 - q_k and
// y = grad f(q_k) - grad f(q_k+1) (the change of grad(-f)), the BFGS update
// (Nocedal & Wright, Numerical Optimization, 2nd ed., eq. 6.19)
//   B <- B - (B s)(B s)^T / (s^T B s) + y y^T / (s^T y)
// keeps B s = y (the secant condition) and B symmetric positive
// semidefinite. A pair along which f is not concave to first order
// (s^T y <= kCurvatureFloor |s| |y|) is skipped (N&W sec. 6.1), as B must
// not model a convex direction as a maximum. B starts, at the first pair,
// from B0 = kInitialScale (y^T y / s^T y) I: Nocedal & Wright's scaling
// (eq. 6.20) shrunk by 1e-6, so that B holds curvature only along the
// directions steps have measured and next to none elsewhere, while it
// stays positive definite (from B0 = 0 the update loses definiteness to
// rounding). The scale comes from the pair itself: no curvature of m has to
// be guessed for an unknown chain.
//
// Where it is used: HierarchicalQpSolver adds dt^2 B to the matrix of a
// level that holds only objectives (hqp3's last level), which turns its
// projected-gradient step into a quasi-Newton step in the null space of
// the levels above (docs/manipulability.md, "Curvature of the objective").
// Memory: Resize allocates; nothing else does.
#pragma once

#include "rcmik/kinematics/types.h"

namespace rcmik {

class SecantModel {
 public:
  static constexpr double kCurvatureFloor = 1e-8;
  static constexpr double kInitialScale = 1e-6;

  // n variables, B = 0, no last point. Allocates.
  void Resize(int num_variables);
  int size() const { return static_cast<int>(B_.rows()); }
  // B = 0 and no last point (the sizes are kept).
  void Clear();
  // The next Update starts a new pair chain (B is kept): the points of
  // different path points are not paired, as the target moved in between.
  void ForgetLastPoint() { has_point_ = false; }
  // The gradient of f (to be maximised) at q; updates B from the pair with
  // the last point, if any. q and gradient must be finite and of size().
  void Update(const VectorX& q, const VectorX& gradient);
  // True while no pair has been taken (B = 0 until then).
  bool empty() const { return empty_; }
  const MatrixX& matrix() const { return B_; }
  // (Copies between models of the same size do not allocate: Eigen assigns
  // in place.)

 private:
  MatrixX B_;
  VectorX q_, gradient_, s_, y_, Bs_;
  bool has_point_ = false;
  bool empty_ = true;
};

}  // namespace rcmik
