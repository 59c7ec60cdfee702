// Tasks by name: one line per task type in task_registry.cc builds it from a
// TaskSpec (the parsed form of a scenario's `tasks:` / `constraints:` entry,
// docs/scenarios.md). Adding a task = its file, its test, one line there.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rcmik/tasks/distance_task.h"
#include "rcmik/tasks/task.h"

namespace rcmik {

struct TaskSpec {
  std::string type;     // registry name: "rcm", "pose", "position", "axis", ...
  double weight = 1.0;  // K_t within its level (> 0)
  // distance: the point frame (or segment start) and segment end ("" for a
  // point), the obstacle (exactly one of sphere / plane) and the clearance.
  std::string frame, segment_end;
  std::optional<Sphere> sphere;
  std::optional<HalfSpace> plane;
  double min = 0.0;     // m
  double damper = 0.5;  // velocity-damper gain of an inequality (0, 1]
  // posture: the reference configuration (chain order).
  VectorX reference;
  // axis: the tool axis in the tip frame.
  Vector3 axis_E = Vector3::UnitZ();
};

// What a task may need beyond its spec: the chain and its RCM shaft frames
// (empty when the scenario has no RCM).
struct TaskBuildContext {
  const Model& model;
  std::string shaft_from, shaft_to;
};

// Builds the task of spec.type; throws InputError naming `where` (e.g.
// "tasks[1][0]") and the field for an unknown type or a bad field.
std::unique_ptr<Task> MakeTask(const TaskSpec& spec, const TaskBuildContext& context,
                               const std::string& where);

// The registered type names, in registry order.
std::vector<std::string> TaskTypes();

// The keys a task entry of `type` may have in a scenario file (type, weight
// and the fields its task reads: axis for axis, reference for posture,
// damper and the obstacle for distance, ...); empty for an unknown type.
std::vector<std::string> TaskKeys(const std::string& type);

}  // namespace rcmik
