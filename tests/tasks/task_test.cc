// Every task of rcmik/tasks/ against central differences of its own value, on the
// robot test set's iiwa chain (12 joints, one prismatic) and KC-2, plus each
// task's meaning (what c = 0 or c >= 0 says), its error and its registry line.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/tasks/distance_task.h"
#include "rcmik/tasks/joint_limit_task.h"
#include "rcmik/tasks/manipulability_task.h"
#include "rcmik/tasks/pose_task.h"
#include "rcmik/tasks/posture_task.h"
#include "rcmik/tasks/rcm_task.h"
#include "rcmik/tasks/task_registry.h"
#include "tests/support/finite_difference.h"
#include "tests/support/input_error_message.h"

namespace rcmik {
namespace {

using testing::MatchesCentralDifference;
using testing::RandomConfiguration;

constexpr int kConfigurations = 10;

struct Chain {
  const char* urdf;
  const char* shaft_from;
  const char* shaft_to;
};
const Chain kChains[] = {{"kc2.urdf", "interface_link", "pitch_link_1"},
                         {"iiwa_insertion.urdf", "interface_link", nullptr}};

Model LoadChain(const char* urdf) {
  return Model::FromUrdfFile(std::string(RCMIK_DATA_DIR) + "/urdf/" + urdf, "base_link", "link_ee");
}

// The frame after interface_link on the chain (the shaft end of any tool).
std::string ShaftEnd(const Model& model, const Chain& chain) {
  if (chain.shaft_to != nullptr) return chain.shaft_to;
  const int pre = model.FrameIndex(chain.shaft_from);
  for (int f = pre + 1; f < model.num_frames(); ++f) {
    if ((model.frames()[f].X_PJ.translation()).norm() > 0.05) return model.frames()[f].link;
  }
  return model.tip_link();
}

// value(q) of a task, with FK at q; `prepare` may set the workspace first.
VectorX Value(const Task& task, const Model& model, TaskWorkspace& ws, const VectorX& q,
              const Pose& X_BEd, const Vector3& trocar) {
  Data data(model);
  ForwardKinematics(model, data, q);
  VectorX value(task.rows());
  MatrixX jacobian(task.rows(), model.num_joints());
  EXPECT_TRUE(task.Evaluate({model, data, q, X_BEd, trocar}, ws, value, jacobian));
  return value;
}

void ExpectJacobianMatchesDifferences(const Task& task, const Model& model, TaskWorkspace& ws,
                                      const VectorX& q, const Pose& X_BEd, const Vector3& trocar,
                                      const std::string& where) {
  Data data(model);
  ForwardKinematics(model, data, q);
  VectorX value(task.rows());
  MatrixX jacobian(task.rows(), model.num_joints());
  ASSERT_TRUE(task.Evaluate({model, data, q, X_BEd, trocar}, ws, value, jacobian)) << where;
  EXPECT_TRUE(MatchesCentralDifference(
      [&](const VectorX& x) { return Value(task, model, ws, x, X_BEd, trocar); }, q, jacobian,
      1e-6))
      << where;
}

// A spec for every registered type, so that a new task is checked here
// without a line of this test: the fields a type does not read are ignored.
TaskSpec GenericSpec(const std::string& type, const Model& model, const std::string& shaft_from,
                     const std::string& shaft_to, int variant) {
  TaskSpec spec;
  spec.type = type;
  spec.frame = shaft_from;
  spec.segment_end = variant % 2 == 0 ? "" : shaft_to;
  if (variant < 2) {
    spec.sphere = Sphere{Vector3(0.3, 0.1, 0.5), 0.05};
  } else {
    spec.plane = HalfSpace{Vector3(0, 0, 0.1), Vector3(0.1, 0.2, 1.0)};
  }
  spec.min = 0.01;
  spec.reference = (model.lower_limits().cwiseMax(-1.0) + model.upper_limits().cwiseMin(1.0)) / 2.0;
  spec.axis_E = Vector3(0.2, 0.3, 0.9).normalized();
  return spec;
}

// Every registered task type on one chain, with a common target and trocar.
class EveryTask : public ::testing::TestWithParam<Chain> {
 protected:
  EveryTask()
      : model_(LoadChain(GetParam().urdf)),
        shaft_to_(ShaftEnd(model_, GetParam())),
        X_BEd_(Exp6((Vector6() << 0.4, -0.1, 0.3, 0.3, -0.2, 0.5).finished())),
        trocar_(0.45, -0.02, 0.4) {}

  // fn(task, type, where) for every type, and for distance its four variants
  // (point/segment x sphere/plane); `where` names the chain, type and variant.
  template <typename Fn>
  void ForEachTask(Fn fn) const {
    const Chain& chain = GetParam();
    const TaskBuildContext context{model_, chain.shaft_from, shaft_to_};
    for (const std::string& type : TaskTypes()) {
      const int variants = type == "distance" ? 4 : 1;
      for (int variant = 0; variant < variants; ++variant) {
        const auto task = MakeTask(GenericSpec(type, model_, chain.shaft_from, shaft_to_, variant),
                                   context, type);
        fn(*task, type,
           std::string(chain.urdf) + " " + type + " variant " + std::to_string(variant));
      }
    }
  }

  const Model model_;
  const std::string shaft_to_;
  const Pose X_BEd_;
  const Vector3 trocar_;
};

TEST_P(EveryTask, JacobianMatchesCentralDifferences) {
  ForEachTask([&](const Task& task, const std::string& type, const std::string& name) {
    for (int k = 0; k < kConfigurations; ++k) {
      const VectorX q = RandomConfiguration(model_.lower_limits(), model_.upper_limits(), 300 + k);
      auto ws = task.MakeWorkspace(model_);
      const std::string where = name + " q#" + std::to_string(k);
      if (type == "rcm") {
        // The rows with the basis frozen at q's shaft direction: the exact
        // Jacobian the NLP backends use (at q it equals the moving basis').
        Value(task, model_, *ws, q, X_BEd_, trocar_);
        RcmTask::FreezeBasis(*ws, RcmTask::State(*ws).shaft_direction_B);
      }
      ExpectJacobianMatchesDifferences(task, model_, *ws, q, X_BEd_, trocar_, where);
    }
  });
}

// The value-only mode (TaskContext::with_jacobian false, the line-search
// trials of IkSolver) gives the full evaluation's value and error exactly,
// for every registered type, from a workspace that last evaluated elsewhere.
TEST_P(EveryTask, ValueOnlyEqualsTheFullEvaluation) {
  Data data(model_);
  ForEachTask([&](const Task& task, const std::string& type, const std::string& name) {
    auto full_ws = task.MakeWorkspace(model_);
    auto value_ws = task.MakeWorkspace(model_);
    VectorX full(task.rows()), value_only(task.rows());
    MatrixX jacobian(task.rows(), model_.num_joints());
    for (int k = 0; k < kConfigurations; ++k) {
      const VectorX q = RandomConfiguration(model_.lower_limits(), model_.upper_limits(), 500 + k);
      const std::string where = name + " q#" + std::to_string(k);
      ForwardKinematics(model_, data, q);
      const bool full_ok =
          task.Evaluate({model_, data, q, X_BEd_, trocar_}, *full_ws, full, jacobian);
      const bool value_ok =
          task.Evaluate({model_, data, q, X_BEd_, trocar_, /*with_jacobian=*/false}, *value_ws,
                        value_only, jacobian);
      EXPECT_EQ(value_ok, full_ok) << where;
      EXPECT_EQ(value_only, full) << where;
      EXPECT_EQ(task.Error(*value_ws, value_only), task.Error(*full_ws, full)) << where;
      if (type == "manipulability" || type == "translational_manipulability") {
        EXPECT_EQ(ManipulabilityTask::Manipulability(*value_ws),
                  ManipulabilityTask::Manipulability(*full_ws))
            << where;
      }
      if (type == "rcm") {
        EXPECT_EQ(RcmTask::State(*value_ws).residual_B, RcmTask::State(*full_ws).residual_B)
            << where;
        EXPECT_EQ(RcmTask::State(*value_ws).error, RcmTask::State(*full_ws).error) << where;
      }
    }
  });
}

// What IkEvaluation passes (a shared FrameJacobianCache and a configuration
// id) changes nothing: through value-only and full evaluations at the same
// configuration, in both orders, and across configurations, every value and
// Jacobian equals that of the same task evaluated alone, bit for bit. Two
// workspaces of each task share the cache, as the pose and the
// manipulability share the tip's Jacobian.
TEST_P(EveryTask, SharedJacobiansAndKeptValuesChangeNothing) {
  Data data(model_);
  FrameJacobianCache cache(model_, 2);
  ForEachTask([&](const Task& task, const std::string&, const std::string& name) {
    auto shared_ws = task.MakeWorkspace(model_);
    auto other_ws = task.MakeWorkspace(model_);
    const int rows = task.rows(), n = model_.num_joints();
    VectorX shared(rows), other(rows), alone(rows);
    MatrixX shared_jacobian = MatrixX::Zero(rows, n), other_jacobian = MatrixX::Zero(rows, n);
    MatrixX alone_jacobian(rows, n);
    for (int k = 0; k < kConfigurations; ++k) {
      const VectorX q = RandomConfiguration(model_.lower_limits(), model_.upper_limits(), 700 + k);
      const std::string where = name + " q#" + std::to_string(k);
      ForwardKinematics(model_, data, q);
      cache.Invalidate();
      auto alone_ws = task.MakeWorkspace(model_);
      ASSERT_TRUE(
          task.Evaluate({model_, data, q, X_BEd_, trocar_}, *alone_ws, alone, alone_jacobian))
          << where;
      // Odd k: value-only first (a trial), then full (the step from it).
      for (const bool with_jacobian : {k % 2 == 1, k % 2 == 0, true}) {
        const TaskContext ctx{model_,  data,          q,      X_BEd_,
                              trocar_, with_jacobian, &cache, cache.configuration()};
        ASSERT_TRUE(task.Evaluate(ctx, *shared_ws, shared, shared_jacobian)) << where;
        ASSERT_TRUE(task.Evaluate(ctx, *other_ws, other, other_jacobian)) << where;
        EXPECT_EQ(shared, alone) << where;
        EXPECT_EQ(other, alone) << where;
        EXPECT_EQ(task.Error(*shared_ws, shared), task.Error(*alone_ws, alone)) << where;
        if (with_jacobian) {
          EXPECT_EQ(shared_jacobian, alone_jacobian) << where;
          EXPECT_EQ(other_jacobian, alone_jacobian) << where;
        }
      }
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Chains, EveryTask, ::testing::ValuesIn(kChains),
                         [](const ::testing::TestParamInfo<Chain>& param) {
                           std::string name = param.param.urdf;
                           return name.substr(0, name.find('.'));
                         });

class TaskMeaning : public ::testing::Test {
 protected:
  TaskMeaning() : model_(LoadChain("kc2.urdf")), data_(model_) {
    q_ = VectorX::Zero(model_.num_joints());
    q_ << 0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0;
    ForwardKinematics(model_, data_, q_);
  }
  VectorX Evaluate(const Task& task, const Pose& X_BEd, const Vector3& trocar, TaskWorkspace& ws) {
    VectorX value(task.rows());
    MatrixX jacobian(task.rows(), model_.num_joints());
    EXPECT_TRUE(task.Evaluate({model_, data_, q_, X_BEd, trocar}, ws, value, jacobian));
    return value;
  }
  Model model_;
  Data data_;
  VectorX q_;
};

TEST_F(TaskMeaning, PoseVariantsVanishAtTheirTarget) {
  const Pose X_BE = data_.X_BF[model_.tip_frame()];
  for (PoseVariant v : {PoseVariant::kFull, PoseVariant::kPosition, PoseVariant::kAxis}) {
    PoseTask task(model_, v);
    auto ws = task.MakeWorkspace(model_);
    const VectorX value = Evaluate(task, X_BE, Vector3::Zero(), *ws);
    EXPECT_LT(value.norm(), 1e-12) << task.type();
    EXPECT_LT(task.Error(*ws, value), 1e-12) << task.type();
  }
  // A target rotated about the tool axis: the axis task is met, the full pose not.
  const Pose spun = X_BE * Pose(Eigen::AngleAxisd(1.0, Vector3::UnitZ()));
  PoseTask axis(model_, PoseVariant::kAxis), full(model_, PoseVariant::kFull);
  auto ws_axis = axis.MakeWorkspace(model_);
  auto ws_full = full.MakeWorkspace(model_);
  EXPECT_LT(axis.Error(*ws_axis, Evaluate(axis, spun, Vector3::Zero(), *ws_axis)), 1e-12);
  EXPECT_NEAR(full.Error(*ws_full, Evaluate(full, spun, Vector3::Zero(), *ws_full)), 1.0, 1e-12);
  // The axis rows are the axis angle's geodesic offset: their norm is the
  // angle, up to pi at the opposite axis (where U^T a_E alone vanished).
  for (const double angle : {0.3, 2.0, 3.1, M_PI}) {
    const Pose turned = X_BE * Pose(Eigen::AngleAxisd(angle, Vector3::UnitX()));
    const VectorX value = Evaluate(axis, turned, Vector3::Zero(), *ws_axis);
    EXPECT_NEAR(value.tail<2>().norm(), angle, 1e-9) << angle;
    EXPECT_NEAR(axis.Error(*ws_axis, value), angle, 1e-9) << angle;
  }
  // A tool axis given as (0, 0, 1e200) is the tip's z (its plain norm
  // overflowed, and the axis became zero).
  PoseTask huge(model_, PoseVariant::kAxis, Vector3(0.0, 0.0, 1e200));
  auto ws_huge = huge.MakeWorkspace(model_);
  const Pose turned = X_BE * Pose(Eigen::AngleAxisd(2.0, Vector3::UnitX()));
  EXPECT_EQ(Evaluate(huge, turned, Vector3::Zero(), *ws_huge),
            Evaluate(axis, turned, Vector3::Zero(), *ws_axis));
}

TEST_F(TaskMeaning, RcmRowsAreTheRcmResidual) {
  RcmTask task(model_, "interface_link", "pitch_link_1");
  auto ws = task.MakeWorkspace(model_);
  const Vector3 trocar(0.406, -0.024, 0.415);
  const VectorX value = Evaluate(task, Pose::Identity(), trocar, *ws);
  const RcmState& state = RcmTask::State(*ws);
  EXPECT_NEAR(value.norm(), state.error, 1e-15);
  EXPECT_NEAR(task.Error(*ws, value), state.error, 1e-15);
  // The trocar is the point's: a moved trocar moves the residual.
  const VectorX moved = Evaluate(task, Pose::Identity(), trocar + Vector3(0.0, 0.003, 0.0), *ws);
  EXPECT_GT((moved - value).norm(), 1e-3);
}

// A trocar past an end of the shaft segment (the line alone through it, or
// beside it): the rows measure it from that end, c = E^T (p_trocar - p_end)
// with E = [d / |d|, a unit vector perpendicular to d and the shaft], so
// |c| = c_1 = |d| = the error, and dc/dq = -E^T dp_end/dq, here against
// central differences of p_end by forward kinematics. (The rows turn with d,
// so their Jacobian is the Gauss-Newton model of d in that frame, not the
// derivative of c_2 = 0.) At the end itself they span the line rows' plane.
TEST_F(TaskMeaning, BeyondTheShaftTheRowsMeasureFromItsEnd) {
  RcmTask task(model_, "interface_link", "pitch_link_1");
  const int pre = task.pre_frame(), post = task.post_frame();
  const Vector3 p_pre = data_.X_BF[pre].translation(), p_post = data_.X_BF[post].translation();
  const Vector3 s = (p_post - p_pre).normalized();
  const Vector3 side = ShaftNormalBasis(s).col(0);
  const int n = model_.num_joints();
  const auto end_position = [&](int frame, const VectorX& q) -> VectorX {
    Data data(model_);
    ForwardKinematics(model_, data, q);
    return data.X_BF[frame].translation();
  };
  struct Case {
    Vector3 trocar;
    int end;
  };
  for (const Case& c : {Case{p_post + 0.05 * s + 0.01 * side, post}, Case{p_post + 0.04 * s, post},
                        Case{p_pre - 0.03 * s + 0.02 * side, pre}}) {
    auto ws = task.MakeWorkspace(model_);
    VectorX value(2);
    MatrixX jacobian(2, n);
    ASSERT_TRUE(
        task.Evaluate({model_, data_, q_, Pose::Identity(), c.trocar}, *ws, value, jacobian));
    const Vector3 d = c.trocar - data_.X_BF[c.end].translation();
    EXPECT_NEAR(value[0], d.norm(), 1e-12);
    EXPECT_NEAR(value[1], 0.0, 1e-12);
    EXPECT_NEAR(task.Error(*ws, value), d.norm(), 1e-12);
    EXPECT_NEAR(RcmTask::State(*ws).segment_error, d.norm(), 1e-12);
    // -jacobian = E^T G, G = dp_end/dq (3 x n, rank 3 on KC-2): recover E.
    MatrixX G(3, n);
    const double h = 1e-6;
    for (int j = 0; j < n; ++j) {
      VectorX plus = q_, minus = q_;
      plus[j] += h;
      minus[j] -= h;
      G.col(j) = (end_position(c.end, plus) - end_position(c.end, minus)) / (2.0 * h);
    }
    const Eigen::Matrix<double, 3, 2> E =
        (-jacobian * G.transpose() * (G * G.transpose()).inverse()).transpose();
    EXPECT_LT((-E.transpose() * G - jacobian).norm(), 1e-6 * jacobian.norm());
    EXPECT_LT((E.transpose() * E - Eigen::Matrix2d::Identity()).norm(), 1e-6);
    EXPECT_LT((E.col(0) - d.normalized()).norm(), 1e-6);
    EXPECT_LT(std::abs(E.col(1).dot(s)), 1e-6);
    // The extra row completes E to an orthonormal frame F of the three
    // directions of d: the three rows are -F^T G (the Gauss-Newton model of
    // the whole of d, which two rows leave one direction short of), value 0.
    VectorX extra_value(1);
    MatrixX extra_jacobian(1, n);
    ASSERT_EQ(task.EvaluateExtra({model_, data_, q_, Pose::Identity(), c.trocar}, *ws, extra_value,
                                 extra_jacobian),
              1);
    EXPECT_NEAR(extra_value[0], 0.0, 1e-12);
    MatrixX all(3, n);
    all << jacobian, extra_jacobian;
    const Matrix3 F = (-all * G.transpose() * (G * G.transpose()).inverse()).transpose();
    EXPECT_LT((-F.transpose() * G - all).norm(), 1e-6 * all.norm());
    EXPECT_LT((F.transpose() * F - Matrix3::Identity()).norm(), 1e-6);
    EXPECT_LT((all.transpose() * all - G.transpose() * G).norm(),
              1e-6 * (G.transpose() * G).norm());
    // Value-only (a trial's evaluation): the same row count and value.
    VectorX value_only(2);
    ASSERT_TRUE(task.Evaluate({model_, data_, q_, Pose::Identity(), c.trocar, false}, *ws,
                              value_only, jacobian));
    EXPECT_EQ(task.EvaluateExtra({model_, data_, q_, Pose::Identity(), c.trocar, false}, *ws,
                                 extra_value, extra_jacobian),
              1);
    EXPECT_NEAR(extra_value[0], 0.0, 1e-12);
    // With a frozen basis (the NLP backends) the rows stay the line's: no extra row.
    RcmTask::FreezeBasis(*ws, s);
    ASSERT_TRUE(
        task.Evaluate({model_, data_, q_, Pose::Identity(), c.trocar}, *ws, value, jacobian));
    EXPECT_EQ(task.EvaluateExtra({model_, data_, q_, Pose::Identity(), c.trocar}, *ws, extra_value,
                                 extra_jacobian),
              0);
  }
  // Just past p_post and just before it, 1 cm beside the line: the two row
  // sets span one plane with one Jacobian there (a rotation of each other).
  const Vector3 offset = 0.01 * side;
  MatrixX outside(2, n), inside(2, n);
  VectorX value(2);
  auto ws = task.MakeWorkspace(model_);
  ASSERT_TRUE(task.Evaluate({model_, data_, q_, Pose::Identity(), p_post + 1e-9 * s + offset}, *ws,
                            value, outside));
  EXPECT_GT(RcmTask::State(*ws).beyond_shaft, 0.0);
  ASSERT_TRUE(task.Evaluate({model_, data_, q_, Pose::Identity(), p_post - 1e-9 * s + offset}, *ws,
                            value, inside));
  EXPECT_EQ(RcmTask::State(*ws).beyond_shaft, 0.0);
  EXPECT_LT((outside.transpose() * outside - inside.transpose() * inside).norm(),
            1e-6 * (inside.transpose() * inside).norm());
  // On the segment the two rows say everything: no extra row.
  VectorX extra_value(1);
  MatrixX extra_jacobian(1, n);
  EXPECT_EQ(task.EvaluateExtra({model_, data_, q_, Pose::Identity(), p_post - 1e-9 * s + offset},
                               *ws, extra_value, extra_jacobian),
            0);
}

TEST_F(TaskMeaning, DistanceIsTheClearanceLeft) {
  const Vector3 p = data_.X_BF[model_.tip_frame()].translation();
  // A plane 5 mm below the tip, normal up: clearance 5 mm - min.
  DistanceTask plane = DistanceTask::ToHalfSpace(
      model_, "link_ee", "", {p - Vector3(0, 0, 0.005), Vector3(0, 0, 2.0)}, 0.002);
  auto ws = plane.MakeWorkspace(model_);
  EXPECT_NEAR(Evaluate(plane, Pose::Identity(), Vector3::Zero(), *ws)[0], 0.003, 1e-12);
  // A normal given as (0, 0, 2e200) is the same plane (its plain norm overflowed).
  DistanceTask huge = DistanceTask::ToHalfSpace(
      model_, "link_ee", "", {p - Vector3(0, 0, 0.005), Vector3(0, 0, 2e200)}, 0.002);
  auto ws_huge = huge.MakeWorkspace(model_);
  EXPECT_NEAR(Evaluate(huge, Pose::Identity(), Vector3::Zero(), *ws_huge)[0], 0.003, 1e-12);
  // A sphere of radius 1 cm centred 3 cm beside the tip: 2 cm - min.
  DistanceTask sphere =
      DistanceTask::ToSphere(model_, "link_ee", "", {p + Vector3(0.03, 0, 0), 0.01}, 0.004);
  auto ws2 = sphere.MakeWorkspace(model_);
  const VectorX value = Evaluate(sphere, Pose::Identity(), Vector3::Zero(), *ws2);
  EXPECT_NEAR(value[0], 0.016, 1e-12);
  EXPECT_EQ(sphere.Error(*ws2, value), 0.0);
  // The tip inside the sphere's clearance: the violation is the error.
  DistanceTask close =
      DistanceTask::ToSphere(model_, "link_ee", "", {p + Vector3(0.03, 0, 0), 0.025}, 0.01);
  auto ws3 = close.MakeWorkspace(model_);
  const VectorX inside = Evaluate(close, Pose::Identity(), Vector3::Zero(), *ws3);
  EXPECT_NEAR(close.Error(*ws3, inside), 0.005, 1e-12);
  // A segment: the shaft's closest point, not its ends.
  const Vector3 a = data_.X_BF[model_.FrameIndex("interface_link")].translation();
  const Vector3 b = data_.X_BF[model_.FrameIndex("pitch_link_1")].translation();
  const Vector3 side = (b - a).cross(Vector3::UnitX()).normalized();
  DistanceTask shaft = DistanceTask::ToSphere(model_, "interface_link", "pitch_link_1",
                                              {(a + b) / 2 + 0.02 * side, 0.005}, 0.0);
  auto ws4 = shaft.MakeWorkspace(model_);
  EXPECT_NEAR(Evaluate(shaft, Pose::Identity(), Vector3::Zero(), *ws4)[0], 0.015, 1e-12);
  // At the sphere's centre the clearance is -radius - min and its row a unit
  // subgradient: across the segment, the base's z for a point (the task had
  // been invalid there, its point numerical_error and its clearance unreported).
  for (const bool segment : {false, true}) {
    const Vector3 centre = segment ? Vector3((a + b) / 2) : p;
    const DistanceTask at_centre =
        segment ? DistanceTask::ToSphere(model_, "interface_link", "pitch_link_1", {centre, 0.01},
                                         0.002)
                : DistanceTask::ToSphere(model_, "link_ee", "", {centre, 0.01}, 0.002);
    auto ws5 = at_centre.MakeWorkspace(model_);
    VectorX value5(1);
    MatrixX jacobian(1, model_.num_joints());
    ASSERT_TRUE(at_centre.Evaluate({model_, data_, q_, Pose::Identity(), Vector3::Zero()}, *ws5,
                                   value5, jacobian))
        << segment;
    EXPECT_NEAR(value5[0], -0.012, 1e-12) << segment;
    EXPECT_TRUE(jacobian.allFinite()) << segment;
    EXPECT_GT(jacobian.norm(), 0.0) << segment;
  }
}

TEST_F(TaskMeaning, JointLimitsAndPosture) {
  JointLimitTask limits(model_);
  auto ws = limits.MakeWorkspace(model_);
  const VectorX value = Evaluate(limits, Pose::Identity(), Vector3::Zero(), *ws);
  EXPECT_EQ(limits.rows(), 2 * model_.num_joints());  // every KC-2 joint has finite limits
  EXPECT_GE(value.minCoeff(), 0.0);
  EXPECT_EQ(limits.Error(*ws, value), 0.0);
  PostureTask posture(model_, q_);
  auto ws2 = posture.MakeWorkspace(model_);
  EXPECT_EQ(Evaluate(posture, Pose::Identity(), Vector3::Zero(), *ws2).norm(), 0.0);
  VectorX outside = q_;
  outside[1] = 10.0;
  EXPECT_THROW(PostureTask(model_, outside), InputError);
}

TEST_F(TaskMeaning, ManipulabilityTaskIsLogM) {
  ManipulabilityTask task(model_);
  auto ws = task.MakeWorkspace(model_);
  const VectorX value = Evaluate(task, Pose::Identity(), Vector3::Zero(), *ws);
  Matrix6X J(6, model_.num_joints());
  FrameJacobian(model_, data_, model_.tip_frame(), J);
  EXPECT_NEAR(value[0], std::log(Manipulability(J)), 1e-12);
  EXPECT_EQ(task.kind(), TaskKind::kObjective);
}

TEST(TaskRegistry, BuildsEveryTypeAndNamesBadInput) {
  const Model model = LoadChain("kc1.urdf");
  const TaskBuildContext context{model, "interface_link", "pitch_link"};
  for (const std::string& type : TaskTypes()) {
    TaskSpec spec;
    spec.type = type;
    spec.frame = "link_ee";
    spec.plane = HalfSpace{Vector3::Zero(), Vector3::UnitZ()};
    spec.reference = VectorX::Zero(model.num_joints());
    const auto task = MakeTask(spec, context, "tasks[0][0]");
    EXPECT_EQ(task->type(), type);
  }
  TaskSpec bogus;
  bogus.type = "bogus";
  EXPECT_EQ(InputErrorMessage([&] { MakeTask(bogus, context, "tasks[1][0]"); }),
            "tasks[1][0]: unknown task type 'bogus' (known: rcm, pose, position, axis, "
            "manipulability, translational_manipulability, joint_limits, posture, distance)");
  TaskSpec far;
  far.type = "distance";
  far.frame = "no_such_link";
  far.sphere = Sphere{Vector3::Zero(), 0.1};
  EXPECT_NE(InputErrorMessage([&] {
              MakeTask(far, context, "constraints[0]");
            }).find("constraints[0]: distance.frame: link 'no_such_link' is not on the chain"),
            std::string::npos);
  TaskSpec no_rcm;
  no_rcm.type = "rcm";
  EXPECT_EQ(InputErrorMessage([&] {
              MakeTask(no_rcm, TaskBuildContext{model, "", ""}, "tasks[0][0]");
            }),
            "tasks[0][0]: rcm: no RCM is given (a trocar and the shaft links)");
}

}  // namespace
}  // namespace rcmik
