#include "rcmik/problems/stack.h"

#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/number.h"
#include "rcmik/tasks/manipulability_task.h"
#include "rcmik/tasks/pose_task.h"
#include "rcmik/tasks/rcm_task.h"

namespace rcmik {
namespace {

constexpr double kNeverBlocks = std::numeric_limits<double>::infinity();

// What the settings give a task of its type: the paper's gains and weights
// for its tasks (Table I: K_r1 / K_t1 the RCM, K_r2 / K_t2 the pose and its
// variants, K_r3 / K_t3 the objectives), the spec's damper as the gain of an
// inequality, 1 for the rest; and its tolerance.
struct TypeParameters {
  double gain;
  double tolerance;
  double weight;           // the paper's weight, which a stack entry's `weight` multiplies
  const char* weight_key;  // its key, "" for 1
};
TypeParameters ParametersOf(const Task& task, double damper, const SolverSettings& s) {
  const TaskGains& g = s.gains;
  const std::string_view type = task.type();
  if (type == "rcm") return {g.K_r1, s.rcm_error_max, g.K_t1, "solver.gains.K_t1"};
  if (type == "pose" || type == "position" || type == "axis") {
    return {g.K_r2, s.max_error, g.K_t2, "solver.gains.K_t2"};
  }
  if (task.kind() == TaskKind::kObjective) {
    return {g.K_r3, kNeverBlocks, g.K_t3, "solver.gains.K_t3"};
  }
  if (task.kind() == TaskKind::kInequality) return {damper, s.max_error, 1.0, ""};
  return {1.0, kNeverBlocks, 1.0, ""};  // posture and other soft equalities
}

// A stack entry of `task`: weight = `weight` times its type's paper weight,
// so that [[rcm], [pose, manipulability]] written out is PaperStack's stack.
StackTask Configure(std::shared_ptr<const Task> task, double weight, double damper,
                    const SolverSettings& s) {
  const TypeParameters p = ParametersOf(*task, damper, s);
  StackTask t;
  t.weight = weight * p.weight;
  t.gain = p.gain;
  t.tolerance = p.tolerance;
  t.task = std::move(task);
  return t;
}

// x and y point the same way (or, with `opposite`, along the same line):
// a task's rows take a direction only normalised.
bool SameDirection(const Vector3& x, const Vector3& y, bool opposite) {
  constexpr double kTolerance = 1e-12;
  Vector3 ux, uy;
  if (!UnitDirection(x, 0.0, ux) || !UnitDirection(y, 0.0, uy)) return x == y;
  return (ux - uy).norm() <= kTolerance || (opposite && (ux + uy).norm() <= kTolerance);
}

// Whether two entries give the same rows: the same type and the same fields
// of that type (TaskKeys), weights and dampers aside.
bool SameRows(const TaskSpec& a, const TaskSpec& b) {
  const auto same_sphere = [](const std::optional<Sphere>& x, const std::optional<Sphere>& y) {
    return x.has_value() == y.has_value() &&
           (!x || (x->center_B == y->center_B && x->radius == y->radius));
  };
  const auto same_plane = [](const std::optional<HalfSpace>& x, const std::optional<HalfSpace>& y) {
    return x.has_value() == y.has_value() &&
           (!x || (x->point_B == y->point_B && SameDirection(x->normal_B, y->normal_B, false)));
  };
  // An axis and its opposite make the same task: the tool axis on the
  // target's, each flipped.
  return a.type == b.type && SameDirection(a.axis_E, b.axis_E, a.type == "axis") &&
         a.reference.size() == b.reference.size() && a.reference == b.reference &&
         a.frame == b.frame && a.segment_end == b.segment_end && a.min == b.min &&
         same_sphere(a.sphere, b.sphere) && same_plane(a.plane, b.plane);
}

}  // namespace

std::vector<std::string> ChainLinks(const Model& model) {
  std::vector<std::string> links;
  links.reserve(model.frames().size());
  for (const Frame& frame : model.frames()) links.push_back(frame.link);
  return links;
}

bool Stack::Has(std::string_view type) const {
  for (const auto& level : levels) {
    for (const StackTask& t : level) {
      if (t.task->type() == type) return true;
    }
  }
  for (const StackTask& t : constraints) {
    if (t.task->type() == type) return true;
  }
  return false;
}

bool Stack::HasInequalities() const {
  if (!constraints.empty()) return true;
  for (const auto& level : levels) {
    for (const StackTask& t : level) {
      if (t.task->kind() == TaskKind::kInequality) return true;
    }
  }
  return false;
}

void CheckPaperWeights(bool with_rcm, const SolverSettings& settings) {
  // A weight of 0 would leave the task out, and every point would then
  // converge without it (a task stack leaves out what it means to).
  auto refuse_zero = [](const char* key, const char* task) {
    throw InputError(std::string("solver.gains.") + key + ": 0 would leave the " + task +
                     " task out of the paper's stack (a point would converge without it); "
                     "give a weight > 0, or choose the tasks with `tasks:` (docs/tasks.md)");
  };
  if (with_rcm && !(settings.gains.K_t1 > 0.0)) refuse_zero("K_t1", "RCM");
  if (!(settings.gains.K_t2 > 0.0)) refuse_zero("K_t2", "pose");
}

Stack PaperStack(const Model& model, const std::string& shaft_from, const std::string& shaft_to,
                 const SolverSettings& settings, StackLayout layout) {
  const TaskGains& g = settings.gains;
  CheckPaperWeights(!shaft_from.empty(), settings);
  std::vector<StackTask> rcm, pose, manipulability;
  if (!shaft_from.empty()) {
    rcm.push_back(
        Configure(std::make_shared<RcmTask>(model, shaft_from, shaft_to), 1.0, 1.0, settings));
  }
  pose.push_back(Configure(std::make_shared<PoseTask>(model), 1.0, 1.0, settings));
  if (settings.manipulability && g.K_t3 > 0.0) {
    manipulability.push_back(
        Configure(std::make_shared<ManipulabilityTask>(model), 1.0, 1.0, settings));
  }
  std::vector<std::vector<StackTask>> levels;
  switch (layout) {
    case StackLayout::kTwoLevel:
      levels = {rcm, pose};
      levels.back().insert(levels.back().end(), manipulability.begin(), manipulability.end());
      break;
    case StackLayout::kThreeLevel:
      levels = {rcm, pose, manipulability};
      break;
    case StackLayout::kWeighted:
      levels = {rcm};
      levels.back().insert(levels.back().end(), pose.begin(), pose.end());
      levels.back().insert(levels.back().end(), manipulability.begin(), manipulability.end());
      break;
  }
  Stack stack;
  stack.chain_links = ChainLinks(model);
  for (auto& level : levels) {
    if (!level.empty()) stack.levels.push_back(std::move(level));
  }
  return stack;
}

Stack BuildStack(const std::vector<std::vector<TaskSpec>>& levels,
                 const std::vector<TaskSpec>& constraints, const TaskBuildContext& context,
                 const SolverSettings& settings) {
  Stack stack;
  stack.chain_links = ChainLinks(context.model);
  // The entries given so far: one with the same type and fields as an
  // earlier one (weights and dampers aside) is the same task twice, its rows
  // repeated (dependent equality rows).
  std::vector<std::pair<const TaskSpec*, std::string>> given;
  const auto once = [&](const TaskSpec& spec, const std::string& where) {
    for (const auto& [earlier, at] : given) {
      if (!SameRows(*earlier, spec)) continue;
      throw InputError(where + ": the same '" + spec.type + "' task as " + at +
                       " (the same fields): its rows would be repeated");
    }
    given.emplace_back(&spec, where);
  };
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const std::string level_where = "tasks[" + std::to_string(k) + "]";
    if (levels[k].empty()) throw InputError(level_where + ": a level needs at least one task");
    std::vector<StackTask> level;
    for (std::size_t i = 0; i < levels[k].size(); ++i) {
      const std::string where = level_where + "[" + std::to_string(i) + "]";
      const TaskSpec& spec = levels[k][i];
      std::shared_ptr<const Task> task = MakeTask(spec, context, where);
      once(spec, where);
      const TypeParameters paper = ParametersOf(*task, spec.damper, settings);
      if (!(paper.weight > 0.0)) {
        throw InputError(where + ": the weight of '" + spec.type + "' multiplies " +
                         paper.weight_key + ", which is " + FormatNumber(paper.weight) +
                         " (a task of weight 0: leave it out)");
      }
      level.push_back(Configure(std::move(task), spec.weight, spec.damper, settings));
    }
    stack.levels.push_back(std::move(level));
  }
  // With an RCM (shaft frames), a stack without the rcm task would report
  // points converged (and RCM errors) that the RCM never constrained.
  if (!context.shaft_from.empty() && !levels.empty()) {
    if (!stack.Has("rcm")) {
      throw InputError(
          "tasks: no level holds the 'rcm' task, though an RCM is given (rcm: or --trocar): "
          "points would converge without it; add rcm to a level, e.g. [[rcm], [pose]], or "
          "give no RCM");
    }
  }
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const std::string where = "constraints[" + std::to_string(i) + "]";
    std::shared_ptr<const Task> task = MakeTask(constraints[i], context, where);
    stack.constraints.push_back(
        Configure(std::move(task), constraints[i].weight, constraints[i].damper, settings));
  }
  const std::string problem = StackOrderProblem(
      stack,
      [](int k, int i) { return "tasks[" + std::to_string(k) + "][" + std::to_string(i) + "]"; },
      [](int j) { return "constraints[" + std::to_string(j) + "]"; });
  if (!problem.empty()) throw InputError(problem);
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    once(constraints[i], "constraints[" + std::to_string(i) + "]");
  }
  return stack;
}

std::string StackOrderProblem(const Stack& stack,
                              const std::function<std::string(int, int)>& task_where,
                              const std::function<std::string(int)>& constraint_where) {
  bool objective_above = false;  // an objective in a higher level
  bool soft_above = false;       // a soft task (a posture, every joint's row) in a higher level
  for (int k = 0; k < stack.num_levels(); ++k) {
    const std::vector<StackTask>& level = stack.levels[static_cast<std::size_t>(k)];
    for (int i = 0; i < static_cast<int>(level.size()); ++i) {
      const Task& task = *level[static_cast<std::size_t>(i)].task;
      const std::string named = task_where(k, i) + ": '" + std::string(task.type()) + "'";
      if (task.kind() != TaskKind::kObjective && objective_above) {
        // An objective never stops asking: a task below it would get nothing.
        return named + " is below an objective (manipulability); objectives go in the last levels";
      }
      if (soft_above) {
        // Its rows fix every joint and it never blocks convergence: a strict
        // solver gives a task below it nothing, and that task never converges.
        return named +
               " is below a posture, which sets every joint: it would get nothing; a posture "
               "goes in the last levels";
      }
    }
    for (const StackTask& t : level) {
      objective_above |= t.task->kind() == TaskKind::kObjective;
      soft_above |= t.task->kind() == TaskKind::kEquality && !t.blocks_convergence();
    }
  }
  for (int j = 0; j < static_cast<int>(stack.constraints.size()); ++j) {
    const Task& task = *stack.constraints[static_cast<std::size_t>(j)].task;
    if (task.kind() != TaskKind::kInequality) {
      return constraint_where(j) + ": '" + std::string(task.type()) +
             "' is not an inequality; constraints are inequalities (put tasks in the levels: a "
             "scenario's tasks:)";
    }
  }
  return {};
}

}  // namespace rcmik
