// The distance constraints and the moving trocar of issue 12, checked
// independently of rcmik's kinematics: each returned q of a tracked path is
// evaluated with orocos-kdl forward kinematics on a chain built from the URDF
// with urdfdom (as tests/kinematics/kdl_agreement_test.cc does), and the
// distances to the scenario's planes and spheres, and the RCM error from
// each point's trocar, are computed here from those frames.
//
//   kc2_helix_tissue_plane, kc1_helix_sphere, and two built here from
//   scenario files plus a plane (the breathing trocar of kc2_helix_breathing
//   under the tissue plane; ur5e_wrist_helix_rcm, a chain of the robot set,
//   with a plane 2 cm above its helix centre): every point's clearance
//   (distance minus min, every constraint) >= -1e-6 m and its RCM error
//   <= rcm_error_max (not wqp's: one level weighs the RCM with the pose),
//   whatever its status (both are hard; a point where a
//   constraint keeps the pose from being reached is not converged, and the
//   plane scenarios' lower turns are such points), and every converged
//   point reaches its pose by KDL;
//   kc2_helix_breathing: every converged or fallback point has the RCM within
//   rcm_error_max of that point's trocar (RcmSpec::TrocarAt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <limits>
#include <string>
#include <vector>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"
#include "tests/support/data_files.h"
#include "tests/support/kdl_chain.h"

namespace rcmik {
namespace {

constexpr double kClearanceTolerance = 1e-6;  // m
// rcmik's FK and KDL's agree to ~1e-12 (kdl_agreement_test); the reported
// clearance and RCM error must match the KDL ones to this.
constexpr double kAgreement = 1e-9;

// A data file, or one of tests/data ("test/<name>").
using testing::ScenarioFile;

// ---- Link origins from the KDL chain (tests/support/kdl_chain.h) ----

class KdlLinks {
 public:
  KdlLinks(const std::string& urdf_file, const std::string& base, const std::string& tip) {
    rcmik::testing::KdlChain kdl = rcmik::testing::KdlChainFromUrdfFile(urdf_file, base, tip);
    chain_ = std::move(kdl.chain);
    links_ = std::move(kdl.links);
  }

  int num_joints() const { return static_cast<int>(chain_.getNrOfJoints()); }

  // The frame of `link` (base frame) at q (chain order).
  KDL::Frame FrameOf(const VectorX& q, const std::string& link) const {
    const auto found = std::find(links_.begin(), links_.end(), link);
    if (found == links_.end()) throw std::runtime_error(link + " is not on the KDL chain");
    const int segments = static_cast<int>(found - links_.begin());
    if (segments == 0) return KDL::Frame::Identity();
    KDL::JntArray joints(chain_.getNrOfJoints());
    for (int j = 0; j < q.size(); ++j) joints(j) = q[j];
    KDL::ChainFkSolverPos_recursive fk(chain_);
    KDL::Frame frame;
    if (fk.JntToCart(joints, frame, segments) < 0) throw std::runtime_error("KDL FK failed");
    return frame;
  }

  // The origin of `link` (base frame) at q (chain order).
  Vector3 Origin(const VectorX& q, const std::string& link) const {
    const KDL::Frame frame = FrameOf(q, link);
    return Vector3(frame.p.x(), frame.p.y(), frame.p.z());
  }

 private:
  KDL::Chain chain_;
  std::vector<std::string> links_;  // links_[k]: tip of segment k-1
};

// ---- Distances computed here, from the spec and KDL's link origins ----

double PointToObstacle(const Vector3& p, const TaskSpec& spec) {
  if (spec.sphere) return (p - spec.sphere->center_B).norm() - spec.sphere->radius;
  const Vector3 n = spec.plane->normal_B.normalized();
  return n.dot(p - spec.plane->point_B);
}

// Distance minus min of one distance spec at q.
double Clearance(const KdlLinks& kdl, const VectorX& q, const TaskSpec& spec) {
  const Vector3 a = kdl.Origin(q, spec.frame);
  if (spec.segment_end.empty()) return PointToObstacle(a, spec) - spec.min;
  const Vector3 b = kdl.Origin(q, spec.segment_end);
  if (spec.plane) {
    return std::min(PointToObstacle(a, spec), PointToObstacle(b, spec)) - spec.min;
  }
  // The segment's closest point to the sphere's centre.
  const Vector3 ab = b - a;
  const double t = std::clamp((spec.sphere->center_B - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return PointToObstacle(a + t * ab, spec) - spec.min;
}

// |p_trocar - p_rcm|, p_rcm the point of the shaft line (p_pre, p_post)
// nearest the trocar (eqs. 15-17).
double RcmError(const KdlLinks& kdl, const VectorX& q, const RcmSpec& rcm, const Vector3& trocar) {
  const Vector3 pre = kdl.Origin(q, rcm.shaft_from);
  const Vector3 post = kdl.Origin(q, rcm.shaft_to);
  const Vector3 axis = post - pre;
  const double lambda = (trocar - pre).dot(axis) / axis.squaredNorm();
  return (trocar - (pre + lambda * axis)).norm();
}

// The position (m) and rotation (rad) error of the tip frame at q from the
// target X_BEd, by KDL.
struct KdlPoseError {
  double position = 0.0, rotation = 0.0;
};
KdlPoseError PoseError(const KdlLinks& kdl, const VectorX& q, const std::string& tip,
                       const Pose& X_BEd) {
  const KDL::Frame frame = kdl.FrameOf(q, tip);
  const Eigen::Matrix3d R = X_BEd.rotation();
  const Vector3 p = X_BEd.translation();
  const KDL::Frame target(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2),
                                        R(2, 0), R(2, 1), R(2, 2)),
                          KDL::Vector(p.x(), p.y(), p.z()));
  const KDL::Twist error = KDL::diff(frame, target);
  return {error.vel.Norm(), error.rot.Norm()};
}

struct Tracked {
  ScenarioInstance instance;
  TrackResult result;
  std::string refusal;  // the InputError of SetupForScenario, "" if set up
};

// Per-point wall-clock budget far above every solve (also under ASan): the
// iteration budget decides, so results do not depend on the machine's load.
constexpr double kTimeBudgetMs = 1e4;

// A tip constraint above the plane z = z (normal +z, min 0).
TaskSpec TipAbovePlane(double z) {
  TaskSpec spec;
  spec.type = "distance";
  spec.frame = "link_ee";
  spec.plane = HalfSpace{Vector3(0.0, 0.0, z), Vector3::UnitZ()};
  return spec;
}

// The plane added to a scenario file that has none (Case::plane).
TaskSpec AddedPlane(const std::string& scenario) {
  // kc2_helix_breathing: kc2_helix_tissue_plane's plane under the same helix.
  if (scenario == "kc2_helix_breathing") return TipAbovePlane(0.279);
  // ur5e_wrist_helix_rcm: 2 cm above the helix centre (z0 = 0.220250 m; the
  // helix rises 4 cm), so that the first half of the points lie below it.
  if (scenario == "ur5e_wrist_helix_rcm") return TipAbovePlane(0.220250 + 0.02);
  throw std::runtime_error("no added plane for " + scenario);
}

Tracked Track(const std::string& scenario, const std::string& solver_name,
              bool added_plane = false) {
  Scenario loaded = LoadScenario(ScenarioFile(scenario));
  if (added_plane) loaded.constraints.push_back(AddedPlane(scenario));
  loaded.solver.max_time_ms = kTimeBudgetMs;
  Tracked t{InstantiateScenario(loaded), {}, {}};
  std::unique_ptr<IkSolver> solver = CreateSolver(solver_name);
  try {
    SetupForScenario(*solver, t.instance, t.instance.scenario.solver);
  } catch (const InputError& e) {
    t.refusal = e.what();
    return t;
  }
  t.result = TrackPath(*solver, t.instance);
  return t;
}

struct Case {
  std::string scenario, solver;
  bool plane = false;  // with AddedPlane(scenario)
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.scenario << (c.plane ? "+plane/" : "/") << c.solver;
}

std::string CaseName(const ::testing::TestParamInfo<Case>& param) {
  std::string scenario = param.param.scenario;
  std::replace(scenario.begin(), scenario.end(), '/', '_');
  return scenario + (param.param.plane ? "_plane_" : "_") + param.param.solver;
}

class DistanceConstraintTest : public ::testing::TestWithParam<Case> {};

TEST_P(DistanceConstraintTest, EveryReturnedQKeepsEveryConstraintByKdl) {
  const Case& c = GetParam();
  const Tracked t = Track(c.scenario, c.solver, c.plane);
  ASSERT_EQ(t.refusal, "") << c.solver << " refused " << c.scenario;
  const Scenario& s = t.instance.scenario;
  ASSERT_FALSE(s.constraints.empty());
  const KdlLinks kdl(s.chain.urdf, s.chain.base, s.chain.tip);
  ASSERT_EQ(kdl.num_joints(), t.instance.model.num_joints());
  ASSERT_EQ(t.result.points.size(), t.instance.path.size());
  ASSERT_TRUE(s.rcm);
  double lowest = std::numeric_limits<double>::infinity();
  int converged = 0;
  for (const PointRecord& p : t.result.points) {
    const std::string where = c.scenario + " " + c.solver + " point " + std::to_string(p.index) +
                              " (" + std::string(ToString(p.status)) + ")";
    double clearance = std::numeric_limits<double>::infinity();
    for (const TaskSpec& spec : s.constraints) {
      clearance = std::min(clearance, Clearance(kdl, p.q, spec));
    }
    EXPECT_GE(clearance, -kClearanceTolerance) << where;
    EXPECT_NEAR(p.min_clearance_m, clearance, kAgreement) << "reported, " << where;
    if (c.solver != "wqp") {
      EXPECT_LE(RcmError(kdl, p.q, *s.rcm, s.rcm->TrocarAt(p.index)), s.solver.rcm_error_max)
          << where;
    }
    lowest = std::min(lowest, clearance);
    if (p.status != SolveStatus::kConverged) continue;
    ++converged;
    // |log6| < max_error bounds both parts of KDL's twist of the error
    // within a factor ~1 + |rotation| (2 leaves room for the metrics).
    const KdlPoseError error = PoseError(kdl, p.q, s.chain.tip, t.instance.path[p.index]);
    EXPECT_LE(error.position, 2.0 * s.solver.max_error) << where;
    EXPECT_LE(error.rotation, 2.0 * s.solver.max_error) << where;
  }
  // The constraint is active somewhere (the scenario files place the
  // obstacles so), and the points away from the obstacle still converge.
  EXPECT_LT(lowest, 1e-4) << c.scenario << " " << c.solver;
  EXPECT_GE(converged, static_cast<int>(t.result.points.size()) / 2) << c.solver;
}

// The QP solvers (hqp: the paper's strict HQP; hqp3; wqp), inequalities
// hard at every level, and the NLP backends ipopt and nlopt (the relaxed
// NLP where the constraints keep the pose from being reached:
// rcmik/solvers/nlp/nlp_solver_base.h). ceres refuses inequalities
// (checked below).
INSTANTIATE_TEST_SUITE_P(
    Obstacles, DistanceConstraintTest,
    ::testing::Values(Case{"kc2_helix_tissue_plane", "hqp"}, Case{"kc1_helix_sphere", "hqp"},
                      Case{"kc2_helix_tissue_plane", "hqp3"}, Case{"kc1_helix_sphere", "hqp3"},
                      Case{"kc2_helix_tissue_plane", "wqp"}, Case{"kc1_helix_sphere", "wqp"},
                      Case{"kc2_helix_breathing", "hqp", true},
                      Case{"ur5e_wrist_helix_rcm", "hqp", true},
                      // Points near the plane where the pose and the RCM
                      // conflict: wqp's whole steps had crossed it by 24 mm.
                      Case{"test/negaxis_plane", "hqp"}, Case{"test/negaxis_plane", "hqp3"},
                      Case{"test/negaxis_plane", "wqp"}),
    CaseName);

INSTANTIATE_TEST_SUITE_P(NlpObstacles, DistanceConstraintTest,
                         ::testing::Values(Case{"kc2_helix_tissue_plane", "ipopt"},
                                           Case{"kc2_helix_tissue_plane", "nlopt"},
                                           Case{"kc1_helix_sphere", "ipopt"},
                                           Case{"kc1_helix_sphere", "nlopt"},
                                           Case{"kc2_helix_breathing", "ipopt", true},
                                           Case{"kc2_helix_breathing", "nlopt", true},
                                           Case{"ur5e_wrist_helix_rcm", "ipopt", true},
                                           Case{"ur5e_wrist_helix_rcm", "nlopt", true}),
                         CaseName);

// A point that stalls (its position and axis cannot both be met, joints on
// their limits) ends within about a tolerance of the wrist-segment plane:
// the hold steps of the levels above the lowest take no step that violates
// an inequality further (they had ended it 0.19 mm across; a helper's
// sweep). The top level's hold may press it by a fraction of a tolerance
// (IkSolver::HoldTopLevel), hence 2 tolerances here.
TEST(DistanceConstraintHoldTest, AStalledPointsHoldStepsDoNotCrossAConstraint) {
  for (const char* solver : {"hqp", "hqp3"}) {
    const Tracked t = Track("test/desk20_segment_plane", solver);
    ASSERT_EQ(t.refusal, "") << solver;
    const Scenario& s = t.instance.scenario;
    const KdlLinks kdl(s.chain.urdf, s.chain.base, s.chain.tip);
    for (const PointRecord& p : t.result.points) {
      const std::string where = std::string(solver) + " point " + std::to_string(p.index) + " (" +
                                std::string(ToString(p.status)) + ")";
      EXPECT_NE(p.status, SolveStatus::kConverged) << "the case no longer stalls: " << where;
      double clearance = std::numeric_limits<double>::infinity();
      for (const TaskSpec& spec : s.constraints) {
        clearance = std::min(clearance, Clearance(kdl, p.q, spec));
      }
      EXPECT_GE(clearance, -2.0 * s.solver.max_error) << where;
      EXPECT_LE(RcmError(kdl, p.q, *s.rcm, s.rcm->TrocarAt(p.index)), s.solver.rcm_error_max)
          << where;
    }
  }
}

// The solvers without inequalities say so at setup, naming themselves.
TEST(DistanceConstraintRefusalTest, SolversWithoutInequalitiesRefuseAtSetup) {
  for (const std::string solver : {"nsp", "ceres"}) {
    const Tracked t = Track("kc1_helix_sphere", solver);
    EXPECT_EQ(t.refusal.rfind(solver + ": ", 0), 0u) << solver << ": '" << t.refusal << "'";
    EXPECT_TRUE(t.result.points.empty());
  }
}

class MovingTrocarTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MovingTrocarTest, TheRcmFollowsTheTrocarAtEveryPointByKdl) {
  const std::string solver = GetParam();
  const Tracked t = Track("kc2_helix_breathing", solver);
  ASSERT_EQ(t.refusal, "") << solver;
  const Scenario& s = t.instance.scenario;
  ASSERT_TRUE(s.rcm && s.rcm->motion);
  const KdlLinks kdl(s.chain.urdf, s.chain.base, s.chain.tip);
  ASSERT_TRUE(t.result.moving_trocar);
  int within = 0;
  double largest_motion = 0.0;
  for (const PointRecord& p : t.result.points) {
    const Vector3 trocar = s.rcm->TrocarAt(p.index);
    EXPECT_LT((p.trocar - trocar).norm(), 1e-15) << "point " << p.index;
    largest_motion = std::max(largest_motion, (trocar - s.rcm->trocar).norm());
    const double error = RcmError(kdl, p.q, *s.rcm, trocar);
    EXPECT_NEAR(p.rcm_error_m, error, kAgreement) << "reported, point " << p.index;
    if (p.status != SolveStatus::kConverged && p.status != SolveStatus::kFallback) continue;
    ++within;
    EXPECT_LE(error, s.solver.rcm_error_max) << solver << " point " << p.index;
  }
  EXPECT_NEAR(largest_motion, 0.005, 1e-4);  // the trocar did move 5 mm
  // The differential solvers converge at every point; the NLP ones did too
  // with this budget (90 leaves room for a stop by their iteration budgets).
  EXPECT_GE(within, solver == "hqp" ? 100 : 90) << solver;
}

INSTANTIATE_TEST_SUITE_P(Breathing, MovingTrocarTest, ::testing::Values("hqp", "ipopt", "nlopt"));

}  // namespace
}  // namespace rcmik
