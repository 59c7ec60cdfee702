#include "rcmik/kinematics/model.h"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/se3.h"

namespace rcmik {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// urdfdom reports parse errors through console_bridge, innermost first
// (e.g. "joint limit: no velocity", then the joint it was parsing): capture
// them all, so the InputError says what was wrong and where instead of
// printing to stderr.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    errors += (errors.empty() ? "" : "; ") + text;
  }
  std::string errors;
};

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& xml, std::string& parse_error) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CapturingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  parse_error = handler.errors;
  return model;
}

bool IsFinite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Pose ToPose(const urdf::Pose& p, const std::string& where) {
  const urdf::Rotation& r = p.rotation;
  if (!IsFinite(p.position) || !std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z) ||
      !std::isfinite(r.w)) {
    throw InputError(where + ": <origin> has a non-finite value");
  }
  Eigen::Quaterniond quaternion(r.w, r.x, r.y, r.z);
  quaternion.normalize();
  Pose X = Pose::Identity();
  X.linear() = quaternion.toRotationMatrix();
  X.translation() = Vector3(p.position.x, p.position.y, p.position.z);
  return X;
}

}  // namespace

Model Model::FromUrdfFile(const std::string& path, const std::string& base_link,
                          const std::string& tip_link) {
  RequireReadableFile(path, "a URDF file");
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot open URDF file");
  std::ostringstream text;
  text << file.rdbuf();
  return FromUrdfString(text.str(), base_link, tip_link, path);
}

Model Model::FromUrdfString(const std::string& xml, const std::string& base_link,
                            const std::string& tip_link, const std::string& source_name) {
  const std::string& src = source_name;
  std::string parse_error;
  const urdf::ModelInterfaceSharedPtr urdf = ParseUrdf(xml, parse_error);
  // A joint cycle (see the walk below) is a cycle of shared_ptrs in urdfdom's
  // tree that would never be freed: clear every link's references on exit.
  const struct TreeReleaser {
    const urdf::ModelInterfaceSharedPtr& model;
    ~TreeReleaser() {
      if (!model) return;
      for (auto& entry : model->links_) entry.second->clear();
    }
  } release_tree{urdf};
  if (!urdf) {
    throw InputError(src + ": not a valid URDF" +
                     (parse_error.empty() ? std::string() : " (" + parse_error + ")"));
  }
  // A URDF is a tree: a link that is the child of two joints is refused
  // (urdfdom keeps one of them, the last by name, and drops the other).
  std::map<std::string, std::string> parent_joint;  // child link -> first joint
  for (const auto& [name, joint] : urdf->joints_) {
    const auto [it, inserted] = parent_joint.emplace(joint->child_link_name, name);
    if (!inserted) {
      throw InputError(src + ": link '" + joint->child_link_name +
                       "' is the child of two joints, '" + it->second + "' and '" + name +
                       "' (a URDF must be a tree)");
    }
  }
  if (!urdf->getLink(base_link)) throw InputError(src + ": no link named '" + base_link + "'");
  if (!urdf->getLink(tip_link)) throw InputError(src + ": no link named '" + tip_link + "'");

  // Walk up from the tip to the base, then reverse into chain order.
  // urdfdom accepts a joint cycle away from the root (e.g. a link that is
  // its own parent), which would make this walk endless: each link once.
  std::vector<urdf::LinkConstSharedPtr> links;
  std::set<std::string> visited;
  for (urdf::LinkConstSharedPtr link = urdf->getLink(tip_link); link; link = link->getParent()) {
    if (!visited.insert(link->name).second) {
      throw InputError(src + ": link '" + link->name +
                       "' is its own ancestor: the joints above it form a cycle");
    }
    links.push_back(link);
    if (link->name == base_link) break;
  }
  if (links.back()->name != base_link) {
    throw InputError(src + ": link '" + tip_link + "' is not below link '" + base_link + "'");
  }
  std::reverse(links.begin(), links.end());

  Model model;
  model.source_ = src;
  model.frames_.reserve(links.size());
  Frame base;
  base.link = base_link;
  model.frames_.push_back(base);

  for (std::size_t k = 1; k < links.size(); ++k) {
    const urdf::JointConstSharedPtr& uj = links[k]->parent_joint;
    const std::string where = src + ": joint '" + uj->name + "'";
    Frame frame;
    frame.link = links[k]->name;
    frame.joint = uj->name;
    frame.parent = static_cast<int>(k) - 1;
    frame.X_PJ = ToPose(uj->parent_to_joint_origin_transform, where);
    if (uj->type != urdf::Joint::FIXED) {
      if (uj->type != urdf::Joint::REVOLUTE && uj->type != urdf::Joint::CONTINUOUS &&
          uj->type != urdf::Joint::PRISMATIC) {
        throw InputError(where +
                         ": only revolute, continuous, prismatic and fixed joints are "
                         "supported");
      }
      if (uj->mimic) throw InputError(where + ": mimic joints are not supported");
      const Vector3 axis(uj->axis.x, uj->axis.y, uj->axis.z);
      if (!axis.allFinite()) throw InputError(where + ": <axis> has a non-finite value");
      if (!UnitDirection(axis, 0.0, frame.axis_J)) throw InputError(where + ": <axis> is zero");
      for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        if (frame.axis_J[b] == 0.0 && frame.axis_J[c] == 0.0 && std::abs(frame.axis_J[a]) == 1.0) {
          frame.coordinate_axis = a;
        }
      }

      Joint joint;
      joint.name = uj->name;
      joint.frame = static_cast<int>(k);
      joint.max_velocity = kInf;
      if (uj->type == urdf::Joint::CONTINUOUS) {
        joint.type = JointType::kContinuous;
        joint.lower = -kInf;
        joint.upper = kInf;
      } else {
        joint.type =
            uj->type == urdf::Joint::REVOLUTE ? JointType::kRevolute : JointType::kPrismatic;
        if (!uj->limits) throw InputError(where + ": <limit> is missing");
        joint.lower = uj->limits->lower;
        joint.upper = uj->limits->upper;
        if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper)) {
          throw InputError(where + ": <limit> lower/upper must be finite");
        }
        if (joint.lower > joint.upper) {
          // Every digit: two limits a rounding apart print alike at 6 digits.
          const auto digits = [](double x) {
            char text[32];
            std::snprintf(text, sizeof text, "%.17g", x);
            return std::string(text);
          };
          throw InputError(where + ": <limit> lower (" + digits(joint.lower) +
                           ") is above upper (" + digits(joint.upper) + ")");
        }
        // urdfdom reads a missing lower or upper as 0, so a <limit> that
        // gives only effort and velocity had locked the joint without a word
        // (equal limits elsewhere lock it on purpose: a joint held at a value).
        if (joint.lower == 0.0 && joint.upper == 0.0) {
          throw InputError(where +
                           ": <limit> lower and upper are both 0, as urdfdom reads them when "
                           "they are missing: the joint could not move; give its range (rad or "
                           "m), or make it a fixed joint");
        }
      }
      if (uj->limits) {
        if (std::isnan(uj->limits->velocity) || uj->limits->velocity < 0.0) {
          throw InputError(where + ": <limit> velocity must be a number >= 0 (0: no limit)");
        }
        if (uj->limits->velocity > 0.0) joint.max_velocity = uj->limits->velocity;
      }
      frame.joint_index = static_cast<int>(model.joints_.size());
      model.joints_.push_back(joint);
    }
    model.frames_.push_back(frame);
  }
  if (model.joints_.empty()) {
    throw InputError(src + ": the chain '" + base_link + "' -> '" + tip_link +
                     "' has no movable joint");
  }

  const int n = model.num_joints();
  model.lower_.resize(n);
  model.upper_.resize(n);
  model.max_velocity_.resize(n);
  for (int i = 0; i < n; ++i) {
    model.lower_[i] = model.joints_[i].lower;
    model.upper_[i] = model.joints_[i].upper;
    model.max_velocity_[i] = model.joints_[i].max_velocity;
  }
  return model;
}

int Model::FindFrame(std::string_view link) const {
  for (int k = 0; k < num_frames(); ++k) {
    if (frames_[k].link == link) return k;
  }
  return -1;
}

int Model::FrameIndex(std::string_view link) const {
  const int k = FindFrame(link);
  if (k < 0) {
    throw InputError(source_ + ": link '" + std::string(link) + "' is not on the chain '" +
                     base_link() + "' -> '" + tip_link() + "'");
  }
  return k;
}

std::vector<std::string> Model::joint_names() const {
  std::vector<std::string> names;
  names.reserve(joints_.size());
  for (const Joint& joint : joints_) names.push_back(joint.name);
  return names;
}

bool Model::SameKinematics(const Model& other) const {
  if (this == &other) return true;
  if (frames_.size() != other.frames_.size() || joints_.size() != other.joints_.size()) {
    return false;
  }
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const Frame &a = frames_[k], &b = other.frames_[k];
    if (a.link != b.link || a.joint != b.joint || a.parent != b.parent ||
        a.joint_index != b.joint_index || a.axis_J != b.axis_J ||
        a.X_PJ.matrix() != b.X_PJ.matrix()) {
      return false;
    }
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint &a = joints_[j], &b = other.joints_[j];
    if (a.name != b.name || a.type != b.type || a.lower != b.lower || a.upper != b.upper ||
        a.max_velocity != b.max_velocity || a.frame != b.frame) {
      return false;
    }
  }
  return true;
}

void Model::CheckConfiguration(const Eigen::Ref<const VectorX>& q, const std::string& what) const {
  if (q.size() != num_joints()) {
    throw InputError(what + ": expected " + std::to_string(num_joints()) + " joint values (" +
                     source_ + "), got " + std::to_string(q.size()));
  }
  for (int i = 0; i < num_joints(); ++i) {
    if (!std::isfinite(q[i])) {
      throw InputError(what + ": value for joint '" + joints_[i].name + "' is not finite");
    }
  }
}

}  // namespace rcmik
