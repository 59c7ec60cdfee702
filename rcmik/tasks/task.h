// A task is one unit of an IK problem: rows c(q) with their Jacobian
// dc/dq, read by every solver family in the form it needs (issue 12):
//
//   equality    c(q) = 0          e.g. the RCM, the pose: the differential
//                                 solvers ask  J qdot = -K_r c  (eq. 1),
//                                 the NLP ones the constraint c(q) = 0;
//   inequality  c(q) >= 0         e.g. a distance to an obstacle: the
//                                 differential solvers ask
//                                 J qdot >= -K_damper c (a velocity damper,
//                                 Faverjon and Tournassoud), the NLP ones
//                                 c(q) >= 0;
//   objective   raise c(q) (1 row) e.g. log m: the differential solvers ask
//                                 J qdot = K_r (eq. 13), the NLP ones
//                                 maximise c.
//
// A Task is a definition: immutable once built (frames resolved, gains
// fixed), shared by every solver. What it needs to evaluate lives in a
// TaskWorkspace it makes (MakeWorkspace), one per evaluating solver or
// thread; Evaluate does not allocate. A task file implements one Task and
// one registry line (rcmik/tasks/task_registry.cc) makes it available by name.
#pragma once

#include <memory>
#include <string_view>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/model.h"

namespace rcmik {

enum class TaskKind { kEquality, kInequality, kObjective };

// What a task sees at one configuration. ForwardKinematics(model, data, q)
// has run; X_BEd is the tip target of the current path point and p_trocar_B
// the trocar at that point (it may move: RcmMotion in rcmik/problems/scenario.h).
// Without with_jacobian only the value (and what Error reads) is wanted, e.g.
// by a line-search trial: a task may then leave the Jacobian as it is and
// skip the work (value-only mode; the value must equal the full evaluation's).
//
// An evaluator that evaluates several tasks, or one configuration more than
// once (a trial, then the step from it), may pass a Jacobian cache and a
// configuration id: tasks on the same frame then share its Jacobian, and a
// task may keep what it computed for an id (nonzero; the same id means the
// same q and kinematics) instead of computing it again.
struct TaskContext {
  const Model& model;
  const Data& data;
  Eigen::Ref<const VectorX> q;  // n joint values, chain order
  const Pose& X_BEd;
  const Vector3& p_trocar_B;
  bool with_jacobian = true;
  FrameJacobianCache* jacobians = nullptr;  // null: each task computes its own
  std::uint64_t configuration = 0;          // 0: unknown, nothing may be kept

  // The geometric Jacobian of `frame` at this configuration: the cache's, or
  // computed into `scratch`.
  const Matrix6X& FrameJacobian(int frame, Matrix6X& scratch) const {
    if (jacobians != nullptr) return jacobians->Get(model, data, frame);
    rcmik::FrameJacobian(model, data, frame, scratch);
    return scratch;
  }
};

// Per-task scratch space, sized for one model.
class TaskWorkspace {
 public:
  virtual ~TaskWorkspace() = default;
};

class Task {
 public:
  virtual ~Task() = default;

  // The registry name of the task's type ("rcm", "pose", "distance", ...).
  virtual std::string_view type() const = 0;
  virtual TaskKind kind() const = 0;
  // Number of rows of c (fixed for the task's life).
  virtual int rows() const = 0;

  virtual std::unique_ptr<TaskWorkspace> MakeWorkspace(const Model& model) const = 0;

  // c(q) into value (rows()) and dc/dq into jacobian (rows() x n; only with
  // ctx.with_jacobian), at the configuration of ctx.data. Returns false where c is undefined (e.g.
  // the shaft frames coincide); value and jacobian are then unspecified.
  virtual bool Evaluate(const TaskContext& ctx, TaskWorkspace& workspace, Eigen::Ref<VectorX> value,
                        Eigen::Ref<MatrixX> jacobian) const = 0;

  // The error a convergence check compares with the task's tolerance, at the
  // last Evaluate (its value and workspace): by default |c| for an equality,
  // the largest violation max(0, -c_i) for an inequality, 0 for an objective.
  virtual double Error(const TaskWorkspace& workspace,
                       const Eigen::Ref<const VectorX>& value) const;

  // Rows an equality task adds to its rows() where those leave a direction
  // of its error free to first order (the RCM with the trocar past an end of
  // its shaft: rcm_task.h), at most max_extra_rows(). EvaluateExtra, called
  // after Evaluate with the same context and workspace, writes them (value:
  // max_extra_rows(); jacobian: max_extra_rows() x n, only with
  // ctx.with_jacobian) and returns how many it wrote, 0 where rows() say
  // everything. The differential solvers (hqp, hqp3, wqp, nsp) take them
  // with the task's rows; the NLP backends, whose constraints must be
  // smooth, and Error do not.
  virtual int max_extra_rows() const { return 0; }
  virtual int EvaluateExtra(const TaskContext& /*ctx*/, const TaskWorkspace& /*workspace*/,
                            Eigen::Ref<VectorX> /*value*/, Eigen::Ref<MatrixX> /*jacobian*/) const {
    return 0;
  }
};

// Frame index of `link` on the model's chain; throws InputError naming the
// task and the link if the link is not on the chain.
int TaskFrame(const Model& model, std::string_view task, std::string_view link);

}  // namespace rcmik
