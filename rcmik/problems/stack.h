// A stack of tasks is data (issue 12): priority levels, highest first, each a
// list of tasks with weights, plus constraints (inequalities) held at every
// level. The solvers consume it (each says at Setup which tasks and kinds it
// can take: IkSolver::CheckStack), and the convergence check reads it.
//
// The paper's stack is PaperStack: [[rcm], [pose, manipulability]] with
// Table I's weights and gains in rcmik's form (rcmik/problems/settings.h); hqp3's
// is [[rcm], [pose], [manipulability]], wqp's one level with all three.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rcmik/problems/settings.h"
#include "rcmik/tasks/task.h"
#include "rcmik/tasks/task_registry.h"

namespace rcmik {

struct StackTask {
  std::shared_ptr<const Task> task;
  double weight = 1.0;  // K_t within its level
  // Equality: K_r of J qdot = -K_r c. Objective: the request K_r of
  // J qdot = K_r (eq. 13). Inequality: the velocity-damper gain of
  // J qdot >= -gain c.
  double gain = 1.0;
  // The task's error (Task::Error) under which it counts as met; +inf for a
  // task that never blocks convergence (objectives, posture).
  double tolerance = 0.0;

  // Whether a point's convergence waits for this task (a finite tolerance);
  // every reader of the tolerance asks this, not isinf/isfinite itself.
  bool blocks_convergence() const { return std::isfinite(tolerance); }
};

struct Stack {
  std::vector<std::vector<StackTask>> levels;  // highest priority first
  std::vector<StackTask> constraints;          // inequalities, held at every level
  // The link of every frame of the chain the tasks were built for, base to
  // tip (their frame indices are that chain's): set by PaperStack and
  // BuildStack, checked by IkSolver::Setup against its model; empty for a
  // stack put together by hand (unchecked). The joint names alone did not
  // tell a chain cut at another tip from its own (a helper's sweep: a
  // stack for kc2 to yaw_link on kc2 to link_ee converged 1.5 cm off).
  std::vector<std::string> chain_links;

  int num_levels() const { return static_cast<int>(levels.size()); }
  // True if some task or constraint has this registry type.
  bool Has(std::string_view type) const;
  // True if any task or constraint is an inequality.
  bool HasInequalities() const;
};

// The link of every frame of `model`, base to tip (Stack::chain_links).
std::vector<std::string> ChainLinks(const Model& model);

// Throws InputError naming the gain if the paper's stack would leave out its
// RCM task (K_t1 = 0, with an RCM) or its pose task (K_t2 = 0).
void CheckPaperWeights(bool with_rcm, const SolverSettings& settings);

// How the paper's three tasks are arranged into levels.
enum class StackLayout {
  kTwoLevel,    // [[rcm], [pose, manipulability]]  (hqp, the paper)
  kThreeLevel,  // [[rcm], [pose], [manipulability]] (hqp3)
  kWeighted,    // [[rcm, pose, manipulability]]     (wqp)
};

// The paper's tasks for `model` in `layout`, with the gains of `settings`.
// The RCM task only with shaft frames (shaft_from non-empty), manipulability
// only if settings.manipulability and K_t3 > 0; empty levels are dropped.
// Throws InputError if K_t1 (with shaft frames) or K_t2 is 0 (CheckPaperWeights).
Stack PaperStack(const Model& model, const std::string& shaft_from, const std::string& shaft_to,
                 const SolverSettings& settings, StackLayout layout = StackLayout::kTwoLevel);

// The order rules of a stack, which BuildStack and IkSolver::Setup (for a
// stack put together by hand) both apply: no task below a level with an
// objective but objectives (an objective never stops asking: a task below it
// gets nothing), none below a level with a posture (its rows set every
// joint), every constraint an inequality. The first entry that breaks one,
// named by `task_where(level, index)` or `constraint_where(index)`
// ("tasks[1][0]", "level 1, task 0"), and why; empty if none.
std::string StackOrderProblem(const Stack& stack,
                              const std::function<std::string(int, int)>& task_where,
                              const std::function<std::string(int)>& constraint_where);

// A stack from a scenario's `tasks:` (levels of specs) and `constraints:`
// (inequality specs); the gains of the paper's tasks come from `settings`
// as in PaperStack, weights from the specs. Throws InputError naming the
// entry ("tasks[1][0]", "constraints[0]") for an unknown type, a bad field,
// an empty level, the same task twice, or a break of StackOrderProblem's rules.
Stack BuildStack(const std::vector<std::vector<TaskSpec>>& levels,
                 const std::vector<TaskSpec>& constraints, const TaskBuildContext& context,
                 const SolverSettings& settings);

}  // namespace rcmik
