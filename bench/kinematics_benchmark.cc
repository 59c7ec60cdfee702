// Kinematics cost on KC-1 (9 joints), KC-2 (11 joints) and the synthetic
// chains of 9-40 joints (tests/support/synthetic_chain.h), per chain:
//   ForwardKinematics alone, ForwardKinematics + tip FrameJacobian,
//   manipulability gradient analytic (FK + J + ManipulabilityAndGradient)
//   versus central differences (FK + J + Manipulability at 2n points,
//   step 1e-6), so that analytic / finite-difference can be reported;
// and, when built with orocos-kdl (RCMIK_BENCH_WITH_KDL), the same chain in
// KDL (built from the same URDF with urdfdom, tests/support/kdl_chain.h):
//   KdlForwardKinematicsTipJacobian: ChainFkSolverPos_recursive (tip) +
//     ChainJntToJacSolver,
//   KdlManipulabilityGradientCentralDifference: 2n times ChainJntToJacSolver
//     + sqrt(det(J J^T)) by an Eigen Cholesky, step 1e-6.
// Every benchmark runs at one fixed configuration: KC's q0 with the tool
// joints at 0.1, 0.2, ... (KC-1, KC-2), the generator's q_ref (synthetic).
// Run and summarise with bench/run_kinematics_benchmarks.sh; the synthetic
// rows also feed bench/run_scaling_benchmarks.sh (docs/scaling.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/model.h"
#include "tests/support/synthetic_chain.h"

#ifdef RCMIK_BENCH_WITH_KDL
#include <Eigen/Cholesky>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include "tests/support/kdl_chain.h"
#endif

namespace rcmik {
namespace {

constexpr double kCentralDifferenceStep = 1e-6;  // rad

// One chain and its fixed configuration, shared by its benchmarks.
struct Chain {
  std::string name;
  std::string urdf;  // the URDF (XML), for the KDL side
  std::string base, tip;
  std::unique_ptr<Model> model;
  VectorX q;
};

std::string DataFile(const std::string& file) { return std::string(RCMIK_DATA_DIR) + "/" + file; }

std::shared_ptr<Chain> PaperChain(const std::string& name, const std::string& file) {
  auto c = std::make_shared<Chain>();
  c->name = name;
  c->base = "base_link";
  c->tip = "link_ee";
  std::ifstream in(DataFile("urdf/" + file));
  std::ostringstream xml;
  xml << in.rdbuf();
  c->urdf = xml.str();
  c->model = std::make_unique<Model>(Model::FromUrdfString(c->urdf, c->base, c->tip, file));
  const int n = c->model->num_joints();
  c->q = VectorX::Zero(n);
  c->q.head(7) << 0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0;
  for (int i = 7; i < n; ++i) c->q[i] = 0.1 * (i - 6);  // tool joints away from 0
  return c;
}

std::shared_ptr<Chain> SyntheticChain(int num_joints) {
  testing::SyntheticChain s = testing::MakeSyntheticChain(DataFile("urdf/kc1.urdf"), num_joints);
  auto c = std::make_shared<Chain>();
  c->name = "Synthetic" + std::to_string(num_joints);
  c->urdf = std::move(s.urdf);
  c->base = s.base;
  c->tip = s.tip;
  c->model = std::make_unique<Model>(std::move(s.model));
  c->q = std::move(s.q_ref);
  return c;
}

// Per-benchmark workspace of rcmik's kinematics.
class RcmikKinematics {
 public:
  explicit RcmikKinematics(const Model& model)
      : model_(model),
        data_(model),
        J_(Matrix6X::Zero(6, model.num_joints())),
        gradient_(VectorX::Zero(model.num_joints())),
        workspace_(model.num_joints()) {}

  void ForwardKinematicsOnly(const VectorX& q) { ForwardKinematics(model_, data_, q); }
  const Matrix6X& TipJacobian(const VectorX& q) {
    ForwardKinematics(model_, data_, q);
    FrameJacobian(model_, data_, model_.tip_frame(), J_);
    return J_;
  }
  // m(q) with a fresh FK and tip Jacobian.
  double ManipulabilityAt(const VectorX& q) { return Manipulability(TipJacobian(q)); }
  const VectorX& AnalyticGradient(const VectorX& q) {
    TipJacobian(q);
    benchmark::DoNotOptimize(
        ManipulabilityAndGradient(J_, ManipulabilityKind::kFull, workspace_, gradient_));
    return gradient_;
  }
  const Data& data() const { return data_; }

 private:
  const Model& model_;
  Data data_;
  Matrix6X J_;
  VectorX gradient_;
  ManipulabilityWorkspace workspace_;
};

// Central differences of m over the joints: 2n evaluations of `m_at`.
template <typename F>
void CentralDifference(F&& m_at, VectorX& q, VectorX& gradient) {
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double qi = q[i];
    q[i] = qi + kCentralDifferenceStep;
    const double m_plus = m_at(q);
    q[i] = qi - kCentralDifferenceStep;
    const double m_minus = m_at(q);
    q[i] = qi;
    gradient[i] = (m_plus - m_minus) / (2.0 * kCentralDifferenceStep);
  }
}

void SetJoints(benchmark::State& state, const Chain& c) {
  state.counters["joints"] = c.model->num_joints();
}

void BM_ForwardKinematics(benchmark::State& state, std::shared_ptr<Chain> c) {
  RcmikKinematics k(*c->model);
  for (auto _ : state) {
    k.ForwardKinematicsOnly(c->q);
    benchmark::DoNotOptimize(k.data().X_BF.back());
    benchmark::ClobberMemory();
  }
  SetJoints(state, *c);
}

void BM_ForwardKinematicsTipJacobian(benchmark::State& state, std::shared_ptr<Chain> c) {
  RcmikKinematics k(*c->model);
  for (auto _ : state) {
    benchmark::DoNotOptimize(k.TipJacobian(c->q).data());
    benchmark::ClobberMemory();
  }
  SetJoints(state, *c);
}

void BM_ManipulabilityGradientAnalytic(benchmark::State& state, std::shared_ptr<Chain> c) {
  RcmikKinematics k(*c->model);
  for (auto _ : state) {
    benchmark::DoNotOptimize(k.AnalyticGradient(c->q).data());
    benchmark::ClobberMemory();
  }
  SetJoints(state, *c);
}

void BM_ManipulabilityGradientCentralDifference(benchmark::State& state, std::shared_ptr<Chain> c) {
  RcmikKinematics k(*c->model);
  VectorX q = c->q, fd_gradient = VectorX::Zero(q.size());
  const auto m_at = [&k](const VectorX& x) { return k.ManipulabilityAt(x); };
  for (auto _ : state) {
    CentralDifference(m_at, q, fd_gradient);
    benchmark::DoNotOptimize(fd_gradient.data());
    benchmark::ClobberMemory();
  }
  // Sanity: the two gradients agree (reported, not timed).
  SetJoints(state, *c);
  state.counters["max_abs_diff_vs_analytic"] =
      (fd_gradient - k.AnalyticGradient(c->q)).cwiseAbs().maxCoeff();
}

#ifdef RCMIK_BENCH_WITH_KDL
// The chain in KDL with its solvers and preallocated arrays.
class KdlKinematics {
 public:
  explicit KdlKinematics(const Chain& c)
      : chain_(testing::KdlChainFromUrdfString(c.urdf, c.base, c.tip).chain),
        fk_(chain_),
        jac_solver_(chain_),
        q_(chain_.getNrOfJoints()),
        J_(chain_.getNrOfJoints()) {}

  int num_joints() const { return static_cast<int>(chain_.getNrOfJoints()); }
  // Tip pose and Jacobian; returns false if a KDL solver reports an error.
  bool PoseAndJacobian(const VectorX& q) {
    q_.data = q;
    return fk_.JntToCart(q_, X_) >= 0 && jac_solver_.JntToJac(q_, J_) >= 0;
  }
  // sqrt(det(J J^T)) of KDL's tip Jacobian at q (0 if J J^T is not positive definite).
  double ManipulabilityAt(const VectorX& q) {
    q_.data = q;
    if (jac_solver_.JntToJac(q_, J_) < 0) return std::nan("");
    A_.noalias() = J_.data * J_.data.transpose();
    llt_.compute(A_);
    return llt_.info() == Eigen::Success ? llt_.matrixLLT().diagonal().prod() : 0.0;
  }
  const Matrix6X& jacobian() const { return J_.data; }

 private:
  KDL::Chain chain_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::ChainJntToJacSolver jac_solver_;
  KDL::JntArray q_;
  KDL::Jacobian J_;
  KDL::Frame X_;
  Matrix6 A_;
  Eigen::LLT<Matrix6> llt_;
};

void BM_KdlForwardKinematicsTipJacobian(benchmark::State& state, std::shared_ptr<Chain> c) {
  KdlKinematics kdl(*c);
  bool ok = true;
  for (auto _ : state) {
    ok = kdl.PoseAndJacobian(c->q) && ok;
    benchmark::DoNotOptimize(kdl.jacobian().data());
    benchmark::ClobberMemory();
  }
  if (!ok) state.SkipWithError("a KDL solver returned an error");
  // Sanity: KDL's and rcmik's tip Jacobians agree (reported, not timed).
  RcmikKinematics k(*c->model);
  SetJoints(state, *c);
  state.counters["max_abs_diff_vs_rcmik"] =
      (kdl.jacobian() - k.TipJacobian(c->q)).cwiseAbs().maxCoeff();
}

void BM_KdlManipulabilityGradientCentralDifference(benchmark::State& state,
                                                   std::shared_ptr<Chain> c) {
  KdlKinematics kdl(*c);
  VectorX q = c->q, fd_gradient = VectorX::Zero(q.size());
  const auto m_at = [&kdl](const VectorX& x) { return kdl.ManipulabilityAt(x); };
  for (auto _ : state) {
    CentralDifference(m_at, q, fd_gradient);
    benchmark::DoNotOptimize(fd_gradient.data());
    benchmark::ClobberMemory();
  }
  if (!fd_gradient.allFinite()) state.SkipWithError("a KDL solver returned an error");
  RcmikKinematics k(*c->model);
  SetJoints(state, *c);
  state.counters["max_abs_diff_vs_analytic"] =
      (fd_gradient - k.AnalyticGradient(c->q)).cwiseAbs().maxCoeff();
}
#endif

void Register(const std::shared_ptr<Chain>& c) {
  const auto add = [&c](const char* what, void (*fn)(benchmark::State&, std::shared_ptr<Chain>)) {
    benchmark::RegisterBenchmark((c->name + "/" + what).c_str(), fn, c);
  };
  add("ForwardKinematics", BM_ForwardKinematics);
  add("ForwardKinematicsTipJacobian", BM_ForwardKinematicsTipJacobian);
  add("ManipulabilityGradientAnalytic", BM_ManipulabilityGradientAnalytic);
  add("ManipulabilityGradientCentralDifference", BM_ManipulabilityGradientCentralDifference);
#ifdef RCMIK_BENCH_WITH_KDL
  add("KdlForwardKinematicsTipJacobian", BM_KdlForwardKinematicsTipJacobian);
  add("KdlManipulabilityGradientCentralDifference", BM_KdlManipulabilityGradientCentralDifference);
#endif
}

}  // namespace
}  // namespace rcmik

int main(int argc, char** argv) {
  rcmik::Register(rcmik::PaperChain("Kc1", "kc1.urdf"));
  rcmik::Register(rcmik::PaperChain("Kc2", "kc2.urdf"));
  for (const int n : rcmik::testing::kSyntheticSizes) rcmik::Register(rcmik::SyntheticChain(n));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
