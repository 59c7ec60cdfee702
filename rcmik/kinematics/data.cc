#include "rcmik/kinematics/data.h"

#include <cassert>

namespace rcmik {

Data::Data(const Model& model)
    : X_BF(model.num_frames(), Pose::Identity()),
      axis_B(3, model.num_joints()),
      origin_B(3, model.num_joints()) {
  axis_B.setZero();
  origin_B.setZero();
}

void ForwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q) {
  assert(q.size() == model.num_joints());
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
      X_BF.linear() = X_BF.linear() * Eigen::AngleAxisd(q[j], frame.axis_J).toRotationMatrix();
    }
  }
}

void FrameJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<Matrix6X> J) {
  assert(frame >= 0 && frame < model.num_frames());
  assert(J.cols() == model.num_joints());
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

}  // namespace rcmik
