// One IK problem, split as the kinematics layer splits Model and Data:
//
//   IkProblem     the definition, immutable once built: the chain, the RCM
//                 geometry, the settings and the task stack; shared by the
//                 solvers that run it.
//   IkEvaluation  one evaluation workspace of a problem: the kinematics, the
//                 stack's rows and the errors at the last evaluated q, and
//                 the trocar of the point being solved. Each solver (and
//                 each thread) owns its own.
//
// The paper's tasks as rows of the stack (rcmik/tasks/):
//   RCM task (eqs. 15-17):  A_1 = J_rcm (3 x n),             b_1 = K_r1 (p_trocar - p_rcm)
//   pose task (eq. 14):     A_2 = -de/dq (6 x n),            b_2 = K_r2 e,  e = Log6(X_BE^-1 X_BEd)
//   manipulability (eq. 13): A_3 = dt grad(m)^T / m (1 x n),  b_3 = K_r3
//   joint limits (eq. 17):  max((q^- - q)/dt, -v_max) <= qdot <= min((q^+ - q)/dt, v_max)
//
// The velocity limits v_max of the URDF bound qdot as well: with the authors'
// dt = 1 they cap the step per iteration, which keeps the differential
// iteration from overshooting when the target is far (e.g. a first path point
// 2.8 rad away from q0's orientation).
// The paper's b_1 is the scalar e_rcm; rcmik uses the residual vector, whose
// norm is e_rcm, so that the row count matches J_rcm. Weights K_t, damping K_d
// and slack weights K_w are applied by the solvers (eq. 1).
// The manipulability row is eq. 13's divided by m: the linearised task on
// log m, d(log m) = dt grad(m)^T qdot / m = K_r3. It asks the same relative
// increase as the paper's row (dm = K_r3 m) but is scale-free: m itself is
// about 0.3-0.8 on KC-1/KC-2 and 3-4 on a 12-joint arm, so one K_t3 weighs it
// alike on every chain (docs/manipulability.md).
#pragma once

#include <optional>
#include <tuple>
#include <utility>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/settings.h"
#include "rcmik/problems/stack.h"

namespace rcmik {

// IkEvaluation::shortfall's ranking of a q that is not an answer.
struct Shortfall {
  double violation = 0.0;  // the inequalities' error ratio beyond 1
  double top = 1.0;        // the top level's error ratio, 1 within its tolerance (or one level)
  double largest = 0.0;    // the largest error ratio of the blocking tasks
  friend bool operator<(const Shortfall& a, const Shortfall& b) {
    return std::tie(a.violation, a.top, a.largest) < std::tie(b.violation, b.top, b.largest);
  }
};

class IkProblem {
 public:
  // Keeps a reference to `model`, which must outlive this object. Without a
  // stack, the paper's (PaperStack, two levels).
  IkProblem(const Model& model, const std::optional<RcmGeometry>& rcm,
            const SolverSettings& settings, const std::optional<Stack>& stack = std::nullopt);
  IkProblem(const Model& model, const std::optional<RcmGeometry>& rcm,
            const SolverSettings& settings, Stack stack);

  const Model& model() const { return model_; }
  const SolverSettings& settings() const { return settings_; }
  bool has_rcm() const { return rcm_.has_value(); }
  // The RCM geometry as given (its trocar is the one before any
  // IkEvaluation::SetTrocar).
  const std::optional<RcmGeometry>& rcm() const { return rcm_; }
  int num_joints() const { return model_.num_joints(); }
  const Stack& stack() const { return stack_; }
  // Damping of the pose task's level in the paper's layout (eq. 1): K_d2 below
  // the RCM, K_d1 when the pose is level 1 (no RCM). The manipulability row
  // shares it, in hqp, hqp3, wqp and nsp alike.
  double pose_damping() const { return has_rcm() ? settings_.gains.K_d2 : settings_.gains.K_d1; }

 private:
  const Model& model_;
  std::optional<RcmGeometry> rcm_;
  Stack stack_;
  SolverSettings settings_;
};

class IkEvaluation {
 public:
  // Sized for `problem`, which must outlive this object. Allocates; nothing
  // after it does.
  explicit IkEvaluation(const IkProblem& problem);
  IkEvaluation(const IkEvaluation&) = delete;
  IkEvaluation& operator=(const IkEvaluation&) = delete;

  const IkProblem& problem() const { return problem_; }
  // The definition's, for brevity at the call sites.
  const Model& model() const { return problem_.model(); }
  const SolverSettings& settings() const { return problem_.settings(); }
  bool has_rcm() const { return problem_.has_rcm(); }
  int num_joints() const { return problem_.num_joints(); }
  const Stack& stack() const { return problem_.stack(); }
  double pose_damping() const { return problem_.pose_damping(); }

  // The trocar of the point being solved (a moving trocar: RcmMotion), until
  // the next call; the problem's own trocar before the first call.
  void SetTrocar(const Vector3& p_trocar_B);

  // Evaluates the stack at q for the target pose, and the errors and m
  // (read from the stack's own RCM, pose and manipulability tasks where it
  // has them: each is computed once). With `with_tasks` false every task runs
  // in its value-only mode (TaskContext::with_jacobian): values, errors and m
  // but no Jacobians, no gradient, no velocity bounds; the cheap check of a
  // trial or a returned configuration. With `with_tasks` but not
  // `with_objectives`, the objective tasks (manipulability) alone stay
  // value-only: m but no gradient, for the steps that do not optimise it.
  // Does not allocate.
  void Evaluate(const Eigen::Ref<const VectorX>& q, const Pose& X_BEd, bool with_tasks = true,
                bool with_objectives = true);

  // Results of the last Evaluate.
  const Data& data() const { return data_; }
  double pose_error() const { return pose_error_; }  // |Log6(X_BE^-1 X_BEd)|
  // m: the trocar to the shaft segment (RcmState::segment_error; eq. 17's
  // distance to the line while the trocar projects onto the segment).
  double rcm_error() const { return has_rcm() ? rcm_state().segment_error : 0.0; }
  // J_rcm only after an Evaluate with tasks.
  const RcmState& rcm_state() const { return *rcm_state_; }
  double manipulability() const { return manipulability_; }  // m of the 6 x n tip Jacobian
  // grad(m) (n), after an Evaluate with tasks and objectives.
  const VectorX& manipulability_gradient() const { return *gradient_; }
  bool rcm_valid() const { return rcm_valid_; }  // false if the shaft frames coincide
  // Every task and constraint of the stack under its tolerance (objectives
  // and posture never block), every task defined at q.
  bool Converged() const;

  // The stack's rows at the last Evaluate (values, Jacobians, errors), in
  // the order of stack().levels[k] and stack().constraints.
  struct TaskRows {
    VectorX value;     // c(q), task.rows()
    MatrixX jacobian;  // dc/dq, task.rows() x n; after an Evaluate with tasks
    // Task::EvaluateExtra's rows: the first extra_rows of extra_value
    // (task.max_extra_rows()) and extra_jacobian (max_extra_rows() x n).
    VectorX extra_value;
    MatrixX extra_jacobian;
    int extra_rows = 0;
    double error = 0.0;
    bool valid = true;  // false where the task is undefined at q
    std::unique_ptr<TaskWorkspace> workspace;
  };
  const TaskRows& level_rows(int level, int index) const { return level_rows_[level][index]; }
  const TaskRows& constraint_rows(int index) const { return constraint_rows_[index]; }
  // The smallest clearance over the stack's distance tasks and constraints
  // (distance minus min, m; negative: violated), +inf without any.
  double min_clearance() const { return min_clearance_; }
  // The error of level k relative to its tolerances: max over its tasks of
  // error / tolerance (0 if it has no blocking task).
  double level_error_ratio(int k) const { return level_error_ratios_[k]; }
  // The same for the top level (0 without levels).
  double top_level_error_ratio() const {
    return level_error_ratios_.empty() ? 0.0 : level_error_ratios_[0];
  }
  // The same over every task and constraint of the stack.
  double error_ratio() const { return error_ratio_; }
  // The same over the inequality tasks and constraints alone (0 without
  // any): how far the hard constraints are violated, in tolerances.
  double inequality_error_ratio() const { return inequality_error_ratio_; }

  // How far the last Evaluate's q is from an answer, to rank unconverged
  // ones (Shortfall, smaller is better): how far the inequalities (distance
  // constraints) are violated beyond their tolerance, then, with two or more
  // levels, the top level's error ratio beyond its tolerance, then the
  // largest error ratio of the blocking tasks. NaN counts as +inf. So a q
  // through an obstacle loses to one that keeps clear: the largest ratio
  // alone had preferred a tip 0.39 m through a plane at pose error 1.06 to a
  // clear attempt at 4.03 (a helper's sweep of the restarts), as the pose
  // and RCM errors alone had returned a restart 28 cm through one and ranked
  // a position or axis stack by the orientation it leaves free; and one that
  // keeps the top level (the RCM) beats one that gives it up for the pose:
  // ipopt's clock-cut iterates at unreachable points, 0.4-1.1 m off the
  // trocar, had ranked ahead of their seeds, which kept it (a helper's sweep).
  Shortfall shortfall() const;

  // Joint-velocity bounds at the last q (rad/s or m/s), eq. 17 and v_max;
  // after an Evaluate with tasks.
  const VectorX& velocity_lower() const { return qdot_lower_; }
  const VectorX& velocity_upper() const { return qdot_upper_; }

 private:
  void EvaluateStack(const Eigen::Ref<const VectorX>& q, const Pose& X_BEd, bool with_jacobian,
                     bool with_objectives);
  void UpdateErrorRatios();  // the ratios above, after EvaluateStack
  TaskRows MakeRows(const StackTask& t) const;

  const IkProblem& problem_;
  std::optional<RcmGeometry> rcm_;  // the problem's, with the current trocar
  std::vector<std::vector<TaskRows>> level_rows_;
  std::vector<TaskRows> constraint_rows_;
  // The stack's tasks that compute what the accessors above report (null:
  // none, computed here): the RCM of rcm_'s shaft, the full pose, the full
  // manipulability.
  const TaskRows* rcm_rows_ = nullptr;
  const TaskRows* pose_rows_ = nullptr;
  const TaskRows* manipulability_rows_ = nullptr;
  double min_clearance_ = 0.0;
  Data data_;
  // The q data_ holds the kinematics of (fk_valid_): an Evaluate at the same
  // q (a trial accepted, then stepped from) does not repeat them.
  VectorX fk_q_;
  bool fk_valid_ = false;
  // Of data_'s configuration, invalidated at each ForwardKinematics; its
  // configuration() is TaskContext::configuration.
  FrameJacobianCache jacobians_;
  ManipulabilityWorkspace manipulability_workspace_;
  RcmState own_rcm_state_;
  const RcmState* rcm_state_ = &own_rcm_state_;
  std::vector<double> level_error_ratios_;  // one per level
  double error_ratio_ = 0.0, inequality_error_ratio_ = 0.0;
  double pose_error_ = 0.0;
  double manipulability_ = 0.0;
  bool rcm_valid_ = true;
  VectorX own_gradient_;
  const VectorX* gradient_ = &own_gradient_;
  VectorX qdot_lower_, qdot_upper_;
};

}  // namespace rcmik
