// The distance constraints and the moving trocar of issue 12, checked
// independently of rcmik's kinematics: each returned q of a tracked path is
// evaluated with orocos-kdl forward kinematics on a chain built from the URDF
// with urdfdom (as tests/kinematics/kdl_agreement_test.cc does), and the
// distances to the scenario's planes and spheres, and the RCM error from
// each point's trocar, are computed here from those frames.
//
//   kc2_helix_tissue_plane, kc1_helix_sphere: every point's clearance
//   (distance minus min, every constraint) >= -1e-6 m, whatever its status
//   (a constraint is hard; a point where it keeps the pose from being reached
//   is not converged, and the plane scenario's lower turns are such points);
//   kc2_helix_breathing: every converged or fallback point has the RCM within
//   rcm_error_max of that point's trocar (RcmSpec::TrocarAt).
#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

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

namespace rcmik {
namespace {

constexpr double kClearanceTolerance = 1e-6;  // m
// rcmik's FK and KDL's agree to ~1e-12 (kdl_agreement_test); the reported
// clearance and RCM error must match the KDL ones to this.
constexpr double kAgreement = 1e-9;

std::string ScenarioFile(const std::string& name) {
  return std::string(RCMIK_DATA_DIR) + "/scenarios/" + name + ".yaml";
}

// ---- A KDL chain from urdfdom, and link origins from it ----

KDL::Frame ToKdl(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w),
                    KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

KDL::Segment ToKdlSegment(const urdf::Joint& joint) {
  const KDL::Frame F = ToKdl(joint.parent_to_joint_origin_transform);
  KDL::Vector axis(joint.axis.x, joint.axis.y, joint.axis.z);
  switch (joint.type) {
    case urdf::Joint::FIXED:
      return KDL::Segment(joint.child_link_name, KDL::Joint(joint.name, KDL::Joint::Fixed), F);
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      axis.Normalize();
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, F.p, F.M * axis, KDL::Joint::RotAxis), F);
    case urdf::Joint::PRISMATIC:
      axis.Normalize();
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, F.p, F.M * axis, KDL::Joint::TransAxis), F);
    default:
      throw std::runtime_error("test URDF has an unsupported joint type: " + joint.name);
  }
}

class KdlLinks {
 public:
  KdlLinks(const std::string& urdf_file, const std::string& base, const std::string& tip) {
    const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_file);
    if (!urdf) throw std::runtime_error("urdfdom could not parse " + urdf_file);
    std::vector<urdf::JointConstSharedPtr> joints;  // tip -> base
    for (urdf::LinkConstSharedPtr link = urdf->getLink(tip); link && link->name != base;
         link = link->getParent()) {
      if (!link->parent_joint) throw std::runtime_error(tip + " is not below " + base);
      joints.push_back(link->parent_joint);
    }
    std::reverse(joints.begin(), joints.end());
    links_.push_back(base);
    for (const auto& joint : joints) {
      chain_.addSegment(ToKdlSegment(*joint));
      links_.push_back(joint->child_link_name);
    }
  }

  int num_joints() const { return static_cast<int>(chain_.getNrOfJoints()); }

  // The origin of `link` (base frame) at q (chain order).
  Vector3 Origin(const VectorX& q, const std::string& link) const {
    const auto found = std::find(links_.begin(), links_.end(), link);
    if (found == links_.end()) throw std::runtime_error(link + " is not on the KDL chain");
    const int segments = static_cast<int>(found - links_.begin());
    if (segments == 0) return Vector3::Zero();
    KDL::JntArray joints(chain_.getNrOfJoints());
    for (int j = 0; j < q.size(); ++j) joints(j) = q[j];
    KDL::ChainFkSolverPos_recursive fk(chain_);
    KDL::Frame frame;
    if (fk.JntToCart(joints, frame, segments) < 0) throw std::runtime_error("KDL FK failed");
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

struct Tracked {
  ScenarioInstance instance;
  TrackResult result;
  std::string refusal;  // the InputError of SetupForScenario, "" if set up
};

// Per-point wall-clock budget far above every solve (also under ASan): the
// iteration budget decides, so results do not depend on the machine's load.
constexpr double kTimeBudgetMs = 1e4;

Tracked Track(const std::string& scenario, const std::string& solver_name) {
  Scenario loaded = LoadScenario(ScenarioFile(scenario));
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
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << "/" << c.solver; }

std::string CaseName(const ::testing::TestParamInfo<Case>& param) {
  return param.param.scenario + "_" + param.param.solver;
}

class DistanceConstraintTest : public ::testing::TestWithParam<Case> {};

TEST_P(DistanceConstraintTest, EveryReturnedQKeepsEveryConstraintByKdl) {
  const Case& c = GetParam();
  const Tracked t = Track(c.scenario, c.solver);
  ASSERT_EQ(t.refusal, "") << c.solver << " refused " << c.scenario;
  const Scenario& s = t.instance.scenario;
  ASSERT_FALSE(s.constraints.empty());
  const KdlLinks kdl(s.chain.urdf, s.chain.base, s.chain.tip);
  ASSERT_EQ(kdl.num_joints(), t.instance.model.num_joints());
  ASSERT_EQ(t.result.points.size(), t.instance.path.size());
  double lowest = std::numeric_limits<double>::infinity();
  int converged = 0;
  for (const PointRecord& p : t.result.points) {
    double clearance = std::numeric_limits<double>::infinity();
    for (const TaskSpec& spec : s.constraints) {
      clearance = std::min(clearance, Clearance(kdl, p.q, spec));
    }
    EXPECT_GE(clearance, -kClearanceTolerance) << c.scenario << " " << c.solver << " point "
                                               << p.index << " (" << ToString(p.status) << ")";
    EXPECT_NEAR(p.min_clearance_m, clearance, kAgreement) << "reported, point " << p.index;
    lowest = std::min(lowest, clearance);
    converged += p.status == SolveStatus::kConverged ? 1 : 0;
  }
  // The constraint is active somewhere (the scenario files place the
  // obstacles so), and the points away from the obstacle still converge.
  EXPECT_LT(lowest, 1e-4) << c.scenario << " " << c.solver;
  EXPECT_GE(converged, static_cast<int>(t.result.points.size()) / 2) << c.solver;
}

// The QP solvers (hqp: the paper's strict HQP; hqp3; wqp), inequalities
// hard at every level. The NLP backends are not listed: measured at the
// time of writing (rcmik track, full paths), ipopt and nlopt accept the
// stack but their unconverged points (nlopt infeasible, ipopt time_budget)
// violate it: tissue plane 38 and 31 of 100 points, down to -21 and -7 mm;
// sphere 3 and 7 points, down to -0.013 and -12.8 mm. ceres refuses
// inequalities (checked below). Add ipopt and nlopt here once they keep
// the constraints at every point they return.
INSTANTIATE_TEST_SUITE_P(
    Obstacles, DistanceConstraintTest,
    ::testing::Values(Case{"kc2_helix_tissue_plane", "hqp"}, Case{"kc1_helix_sphere", "hqp"},
                      Case{"kc2_helix_tissue_plane", "hqp3"}, Case{"kc1_helix_sphere", "hqp3"},
                      Case{"kc2_helix_tissue_plane", "wqp"}, Case{"kc1_helix_sphere", "wqp"}),
    CaseName);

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
