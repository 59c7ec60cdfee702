// Forward kinematics and frame Jacobians.
//
// Usage: Data data(model); ForwardKinematics(model, data, q); then
// FrameJacobian(model, data, frame, J). Data is sized once from the model;
// no call below allocates.
#pragma once

#include <vector>

#include "rcmik/kinematics/model.h"

namespace rcmik {

struct Data {
  explicit Data(const Model& model);

  std::vector<Pose> X_BF;  // pose of every frame in the base, filled by ForwardKinematics
  Matrix3X axis_B;         // 3 x n: unit axis of each movable joint, in the base frame
  Matrix3X origin_B;       // 3 x n: origin of each movable joint frame, in the base frame
};

// Fills data.X_BF, data.axis_B and data.origin_B. q: n joint values in chain order
// (rad or m). Sizes are checked only in debug builds; validate user input with
// Model::CheckConfiguration.
void ForwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q);

// J (6 x n): geometric Jacobian of frame `frame`, rows [linear; angular] of the
// frame's origin, expressed in the base frame. Columns of joints that do not move
// the frame are zero. Requires ForwardKinematics at the same q.
void FrameJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<Matrix6X> J);

}  // namespace rcmik
