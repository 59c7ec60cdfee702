#include "rcmik/tasks/task_registry.h"

#include <cmath>
#include <functional>
#include <initializer_list>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/tasks/joint_limit_task.h"
#include "rcmik/tasks/manipulability_task.h"
#include "rcmik/tasks/pose_task.h"
#include "rcmik/tasks/posture_task.h"
#include "rcmik/tasks/rcm_task.h"

namespace rcmik {
namespace {

using Factory = std::function<std::unique_ptr<Task>(const TaskSpec&, const TaskBuildContext&)>;

std::unique_ptr<Task> MakeRcm(const TaskSpec& /*spec*/, const TaskBuildContext& c) {
  if (c.shaft_from.empty()) throw InputError("rcm: no RCM is given (a trocar and the shaft links)");
  return std::make_unique<RcmTask>(c.model, c.shaft_from, c.shaft_to);
}

std::unique_ptr<Task> MakeDistance(const TaskSpec& s, const TaskBuildContext& c) {
  if (s.sphere.has_value() == s.plane.has_value()) {
    throw InputError("distance: give exactly one of sphere and plane");
  }
  if (s.sphere) {
    return std::make_unique<DistanceTask>(
        DistanceTask::ToSphere(c.model, s.frame, s.segment_end, *s.sphere, s.min));
  }
  return std::make_unique<DistanceTask>(
      DistanceTask::ToHalfSpace(c.model, s.frame, s.segment_end, *s.plane, s.min));
}

// One line per task type: its name, the spec keys it reads besides type and
// weight (TaskKeys), its factory.
const struct {
  const char* type;
  std::initializer_list<const char*> keys;
  Factory make;
} kTasks[] = {
    {"rcm", {}, MakeRcm},
    {"pose",
     {},
     [](const TaskSpec&, const TaskBuildContext& c) {
       return std::make_unique<PoseTask>(c.model, PoseVariant::kFull);
     }},
    {"position",
     {},
     [](const TaskSpec&, const TaskBuildContext& c) {
       return std::make_unique<PoseTask>(c.model, PoseVariant::kPosition);
     }},
    {"axis",
     {"axis"},
     [](const TaskSpec& s, const TaskBuildContext& c) {
       return std::make_unique<PoseTask>(c.model, PoseVariant::kAxis, s.axis_E);
     }},
    {"manipulability",
     {},
     [](const TaskSpec&, const TaskBuildContext& c) {
       return std::make_unique<ManipulabilityTask>(c.model, ManipulabilityKind::kFull);
     }},
    {"translational_manipulability",
     {},
     [](const TaskSpec&, const TaskBuildContext& c) {
       return std::make_unique<ManipulabilityTask>(c.model, ManipulabilityKind::kTranslational);
     }},
    {"joint_limits",
     {"damper"},
     [](const TaskSpec&, const TaskBuildContext& c) {
       return std::make_unique<JointLimitTask>(c.model);
     }},
    {"posture",
     {"reference"},
     [](const TaskSpec& s, const TaskBuildContext& c) {
       if (s.reference.size() == 0) {
         throw InputError("posture: missing required key reference (the joint values to pull to)");
       }
       return std::make_unique<PostureTask>(c.model, s.reference);
     }},
    {"distance", {"damper", "frame", "segment", "sphere", "plane", "min"}, MakeDistance},
};

}  // namespace

std::unique_ptr<Task> MakeTask(const TaskSpec& spec, const TaskBuildContext& context,
                               const std::string& where) {
  if (!std::isfinite(spec.weight) || spec.weight <= 0.0) {
    throw InputError(where + ".weight: must be a finite number > 0");
  }
  if (!std::isfinite(spec.damper) || spec.damper <= 0.0 || spec.damper > 1.0) {
    throw InputError(where + ".damper: must be in (0, 1]");
  }
  for (const auto& entry : kTasks) {
    if (spec.type != entry.type) continue;
    try {
      return entry.make(spec, context);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  std::string known;
  for (const auto& entry : kTasks) known += (known.empty() ? "" : ", ") + std::string(entry.type);
  throw InputError(where + ": unknown task type '" + spec.type + "' (known: " + known + ")");
}

std::vector<std::string> TaskKeys(const std::string& type) {
  for (const auto& entry : kTasks) {
    if (type != entry.type) continue;
    std::vector<std::string> keys = {"type", "weight"};
    keys.insert(keys.end(), entry.keys.begin(), entry.keys.end());
    return keys;
  }
  return {};
}

std::vector<std::string> TaskTypes() {
  std::vector<std::string> types;
  for (const auto& entry : kTasks) types.emplace_back(entry.type);
  return types;
}

}  // namespace rcmik
