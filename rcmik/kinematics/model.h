// The kinematic model of a serial chain, loaded once from a URDF file and
// immutable afterwards. Per-call results live in a Data workspace
// (rcmik/kinematics/data.h), so one Model can serve many threads.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rcmik/kinematics/types.h"

namespace rcmik {

enum class JointType { kRevolute, kContinuous, kPrismatic };

// A movable joint, in chain order (index = column of every Jacobian).
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  double lower = 0.0;         // rad or m; -inf for continuous joints
  double upper = 0.0;         // rad or m; +inf for continuous joints
  double max_velocity = 0.0;  // rad/s or m/s; +inf when the URDF gives none or 0
  int frame = -1;             // index of the frame this joint moves (its child link)
};

// One link frame on the chain. Frame 0 is the base link, the last one the tip.
// X_{B,F} = X_{B,parent} * X_PJ * motion(q_joint)  (motion = identity if fixed).
struct Frame {
  std::string link;              // URDF link name
  std::string joint;             // URDF name of the joint from the parent frame ("" for the base)
  int parent = -1;               // index of the parent frame, -1 for the base
  Pose X_PJ = Pose::Identity();  // joint origin in the parent link frame
  int joint_index = -1;          // index into joints(), -1 for a fixed joint
  Vector3 axis_J = Vector3::Zero();  // unit joint axis in the joint frame (movable only)
  // 0, 1 or 2 where axis_J is exactly +-x, +-y or +-z (most URDF joints), else -1.
  int coordinate_axis = -1;
};

class Model {
 public:
  // Extracts the chain base_link -> tip_link. Throws InputError naming the
  // file, link or joint when the file is missing or malformed, a link is not
  // in the URDF, the tip is not below the base, the chain has no movable
  // joint, an axis is zero or non-finite, a limit is inverted, or an origin
  // is non-finite. Planar and floating joints are rejected.
  static Model FromUrdfFile(const std::string& path, const std::string& base_link,
                            const std::string& tip_link);
  static Model FromUrdfString(const std::string& xml, const std::string& base_link,
                              const std::string& tip_link,
                              const std::string& source_name = "<string>");

  int num_joints() const { return static_cast<int>(joints_.size()); }
  int num_frames() const { return static_cast<int>(frames_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Frame>& frames() const { return frames_; }
  int tip_frame() const { return num_frames() - 1; }
  const std::string& base_link() const { return frames_.front().link; }
  const std::string& tip_link() const { return frames_.back().link; }
  const std::string& source() const { return source_; }

  // Index of a link frame on the chain; throws InputError if it is not on it.
  int FrameIndex(std::string_view link) const;
  // Same, but returns -1 instead of throwing.
  int FindFrame(std::string_view link) const;

  std::vector<std::string> joint_names() const;
  const VectorX& lower_limits() const { return lower_; }
  const VectorX& upper_limits() const { return upper_; }
  const VectorX& velocity_limits() const { return max_velocity_; }

  // Throws InputError naming `what` if q has the wrong size or a non-finite value.
  void CheckConfiguration(const Eigen::Ref<const VectorX>& q, const std::string& what) const;

  // The same chain as `other`, bit for bit: its frames' links, joints,
  // origins and axes, and its joints' types and limits (the source aside).
  // Links of the same names alone do not say it: a URDF with one origin 4 cm
  // longer had been taken for a scenario's chain (a helper's sweep).
  bool SameKinematics(const Model& other) const;

 private:
  Model() = default;
  std::string source_;
  std::vector<Joint> joints_;
  std::vector<Frame> frames_;
  VectorX lower_, upper_, max_velocity_;
};

}  // namespace rcmik
