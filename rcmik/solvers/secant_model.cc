#include "rcmik/solvers/secant_model.h"

#include <cmath>

namespace rcmik {

void SecantModel::Resize(int num_variables) {
  B_.setZero(num_variables, num_variables);
  q_.setZero(num_variables);
  gradient_.setZero(num_variables);
  s_.setZero(num_variables);
  y_.setZero(num_variables);
  Bs_.setZero(num_variables);
  has_point_ = false;
  empty_ = true;
}

void SecantModel::Clear() {
  B_.setZero();
  has_point_ = false;
  empty_ = true;
}

void SecantModel::Update(const VectorX& q, const VectorX& gradient) {
  if (has_point_) {
    s_ = q - q_;
    y_ = gradient_ - gradient;  // grad(-f) at q minus at the last point
    const double sy = s_.dot(y_);
    if (sy > kCurvatureFloor * s_.norm() * y_.norm()) {
      const Eigen::Index n = B_.rows();
      if (empty_) {
        B_.setIdentity();
        B_ *= kInitialScale * y_.squaredNorm() / sy;
      }
      Bs_.noalias() = B_ * s_;
      const double a = 1.0 / s_.dot(Bs_);  // > 0: B is positive definite
      const double b = 1.0 / sy;
      // The lower triangle, column by column (contiguous), then mirrored: B
      // stays exactly symmetric.
      for (Eigen::Index j = 0; j < n; ++j) {
        double* column = &B_(0, j);
        for (Eigen::Index i = j; i < n; ++i) {
          column[i] += b * y_[i] * y_[j] - a * Bs_[i] * Bs_[j];
        }
      }
      for (Eigen::Index j = 0; j < n; ++j) {
        for (Eigen::Index i = j + 1; i < n; ++i) B_(j, i) = B_(i, j);
      }
      empty_ = false;
    }
  }
  q_ = q;
  gradient_ = gradient;
  has_point_ = true;
}

}  // namespace rcmik
