#include "rcmik/kinematics/data.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rcmik/kinematics/input_error.h"

namespace rcmik {

Data::Data(const Model& model)
    : X_BF(model.num_frames(), Pose::Identity()),
      axis_B(3, model.num_joints()),
      origin_B(3, model.num_joints()) {
  axis_B.setZero();
  origin_B.setZero();
}

namespace {

// R <- R Rot(axis, angle). A joint axis along +-x, +-y or +-z (most URDF
// joints; Frame::coordinate_axis, found at load) rotates two columns of R;
// any other takes the Rodrigues matrix.
void RotateAboutAxis(const Frame& frame, double angle, Eigen::Ref<Matrix3> R) {
  const Vector3& axis = frame.axis_J;
  const int a = frame.coordinate_axis;
  if (a < 0) {
    R = R * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    return;
  }
  const int b = (a + 1) % 3, c = (a + 2) % 3;
#if defined(__GLIBC__)
  // One call for both (glibc's sincos: the same values as sin and cos,
  // one range reduction); sin is odd, so axis[a] = -1 flips its sign.
  double s = 0.0, co = 1.0;
  sincos(angle, &s, &co);
  s *= axis[a];
#else
  const double s = std::sin(axis[a] * angle), co = std::cos(angle);
#endif
  const Vector3 rb = R.col(b), rc = R.col(c);
  R.col(b) = co * rb + s * rc;
  R.col(c) = co * rc - s * rb;
}

// Data of another model, read or written past its end, would corrupt
// memory: a mismatch is an InputError (three comparisons per call).
void CheckData(const Model& model, const Data& data, const char* function) {
  if (static_cast<int>(data.X_BF.size()) != model.num_frames() ||
      data.axis_B.cols() != model.num_joints()) {
    throw InputError(std::string(function) + ": the Data holds " +
                     std::to_string(data.X_BF.size()) + " frames and " +
                     std::to_string(data.axis_B.cols()) + " joints, the model " +
                     std::to_string(model.num_frames()) + " and " +
                     std::to_string(model.num_joints()) + ": a Data of another model");
  }
}

}  // namespace

void ForwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q) {
  CheckData(model, data, "ForwardKinematics");
  if (q.size() != model.num_joints()) {
    throw InputError("ForwardKinematics: q has " + std::to_string(q.size()) +
                     " values, the chain " + std::to_string(model.num_joints()) + " joints");
  }
  const std::vector<Frame>& frames = model.frames();
  data.X_BF[0].setIdentity();
  for (int k = 1; k < model.num_frames(); ++k) {
    const Frame& frame = frames[k];
    Pose& X_BF = data.X_BF[k];
    X_BF = data.X_BF[frame.parent] * frame.X_PJ;  // the joint frame, before its motion
    const int j = frame.joint_index;
    if (j < 0) continue;
    data.origin_B.col(j) = X_BF.translation();
    data.axis_B.col(j).noalias() = X_BF.linear() * frame.axis_J;
    if (model.joints()[j].type == JointType::kPrismatic) {
      X_BF.translation() += q[j] * data.axis_B.col(j);
    } else {
      RotateAboutAxis(frame, q[j], X_BF.linear());
    }
  }
}

void FrameJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<Matrix6X> J) {
  CheckData(model, data, "FrameJacobian");
  if (frame < 0 || frame >= model.num_frames() || J.cols() != model.num_joints()) {
    throw InputError("FrameJacobian: frame " + std::to_string(frame) + " of " +
                     std::to_string(model.num_frames()) + ", J with " + std::to_string(J.cols()) +
                     " columns for " + std::to_string(model.num_joints()) + " joints");
  }
  const Vector3 p_BF = data.X_BF[frame].translation();
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints()[j];
    if (joint.frame > frame) {
      J.col(j).setZero();
    } else if (joint.type == JointType::kPrismatic) {
      J.col(j).head<3>() = data.axis_B.col(j);
      J.col(j).tail<3>().setZero();
    } else {
      const Vector3 axis = data.axis_B.col(j);
      J.col(j).head<3>() = axis.cross(p_BF - data.origin_B.col(j));
      J.col(j).tail<3>() = axis;
    }
  }
}

FrameJacobianCache::FrameJacobianCache(const Model& model, int capacity)
    : entries_(static_cast<std::size_t>(std::max(capacity, 2))) {
  for (Entry& e : entries_) e.J.setZero(6, model.num_joints());
}

void FrameJacobianCache::Invalidate() {
  for (Entry& e : entries_) e.frame = -1;
  ++configuration_;
}

const Matrix6X& FrameJacobianCache::Get(const Model& model, const Data& data, int frame) {
  ++requests_;
  for (Entry& e : entries_) {
    if (e.frame == frame) {
      e.used = requests_;
      return e.J;
    }
  }
  // The first empty entry, else the least recently used one.
  Entry* slot = &entries_.front();
  for (Entry& e : entries_) {
    if (e.frame < 0) {
      slot = &e;
      break;
    }
    if (e.used < slot->used) slot = &e;
  }
  FrameJacobian(model, data, frame, slot->J);
  slot->frame = frame;
  slot->used = requests_;
  return slot->J;
}

}  // namespace rcmik
