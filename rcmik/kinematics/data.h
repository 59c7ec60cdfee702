// Forward kinematics and frame Jacobians.
//
// Usage: Data data(model); ForwardKinematics(model, data, q); then
// FrameJacobian(model, data, frame, J). Data is sized once from the model;
// no call below allocates.
#pragma once

#include <cstdint>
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
// (rad or m). Throws InputError if q is not of size n or data is not of this
// model's size (values are not checked: validate user input with
// Model::CheckConfiguration).
void ForwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q);

// J (6 x n): geometric Jacobian of frame `frame`, rows [linear; angular] of the
// frame's origin, expressed in the base frame. Columns of joints that do not move
// the frame are zero. Requires ForwardKinematics at the same q. Throws
// InputError for a frame out of range, J not 6 x n, or data of another size.
void FrameJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<Matrix6X> J);

// The frame Jacobians of one configuration, each computed once: Get(frame)
// computes it on its first request after Invalidate() and returns the stored
// one after that, so that tasks on the same frame (the pose and the
// manipulability at the tip) share it. Call Invalidate() after every
// ForwardKinematics. Holds up to `capacity` frames, at least 2 (sized once,
// no call below allocates); a request beyond them replaces the least
// recently used one, so a task may hold two frames' Jacobians at once.
class FrameJacobianCache {
 public:
  FrameJacobianCache(const Model& model, int capacity);

  // The configuration changed: every frame is recomputed on request.
  void Invalidate();
  // Counts the Invalidate() calls: an id of the configuration the cache is
  // for (nonzero after the first call), e.g. TaskContext::configuration.
  std::uint64_t configuration() const { return configuration_; }
  // Requires ForwardKinematics(model, data, q) at the q of the last
  // Invalidate(). The reference is valid until the next Invalidate() or
  // until `capacity` other frames have been requested.
  const Matrix6X& Get(const Model& model, const Data& data, int frame);

 private:
  struct Entry {
    Matrix6X J;
    int frame = -1;          // -1: empty, or stale since the last Invalidate
    std::uint64_t used = 0;  // request counter at the last use
  };
  std::vector<Entry> entries_;
  std::uint64_t requests_ = 0;
  std::uint64_t configuration_ = 0;
};

}  // namespace rcmik
