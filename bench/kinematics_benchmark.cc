// Kinematics cost on KC-1 (9 joints) and KC-2 (11 joints):
//   ForwardKinematics alone, ForwardKinematics + tip FrameJacobian,
//   manipulability gradient analytic (FK + J + ManipulabilityAndGradient)
//   versus central differences (FK + J + Manipulability at 2n points,
//   step 1e-6), so that analytic / finite-difference can be reported.
// Every benchmark runs at one fixed configuration near q0 (tool joints off 0).
// Run and summarise with bench/run_kinematics_benchmarks.sh.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/kinematics/model.h"

namespace rcmik {
namespace {

constexpr double kCentralDifferenceStep = 1e-6;  // rad

class ChainFixture : public benchmark::Fixture {
 public:
  explicit ChainFixture(std::string file) : file_(std::move(file)) {}

  void SetUp(const benchmark::State&) override {
    model_ = std::make_unique<Model>(Model::FromUrdfFile(
        std::string(RCMIK_DATA_DIR) + "/urdf/" + file_, "base_link", "link_ee"));
    data_ = std::make_unique<Data>(*model_);
    const int n = model_->num_joints();
    q_ = VectorX::Zero(n);
    q_.head(7) << 0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0;
    for (int i = 7; i < n; ++i) q_[i] = 0.1 * (i - 6);  // tool joints away from 0
    J_ = Matrix6X::Zero(6, n);
    gradient_ = VectorX::Zero(n);
    workspace_ = std::make_unique<ManipulabilityWorkspace>(n);
  }
  void TearDown(const benchmark::State&) override {
    workspace_.reset();
    data_.reset();
    model_.reset();
  }

 protected:
  const Model& model() const { return *model_; }

  // m(q) with a fresh FK and tip Jacobian.
  double ManipulabilityAt(const VectorX& q) {
    ForwardKinematics(*model_, *data_, q);
    FrameJacobian(*model_, *data_, model_->tip_frame(), J_);
    return Manipulability(J_);
  }

  double AnalyticGradient(const VectorX& q) {
    ForwardKinematics(*model_, *data_, q);
    FrameJacobian(*model_, *data_, model_->tip_frame(), J_);
    return ManipulabilityAndGradient(J_, ManipulabilityKind::kFull, *workspace_, gradient_);
  }

  // Central differences: 2n evaluations of FK + J + m.
  void FiniteDifferenceGradient(VectorX& q, Eigen::Ref<VectorX> gradient) {
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double qi = q[i];
      q[i] = qi + kCentralDifferenceStep;
      const double m_plus = ManipulabilityAt(q);
      q[i] = qi - kCentralDifferenceStep;
      const double m_minus = ManipulabilityAt(q);
      q[i] = qi;
      gradient[i] = (m_plus - m_minus) / (2.0 * kCentralDifferenceStep);
    }
  }

  void RunForwardKinematics(benchmark::State& state) {
    for (auto _ : state) {
      ForwardKinematics(*model_, *data_, q_);
      benchmark::DoNotOptimize(data_->X_BF.back());
      benchmark::ClobberMemory();
    }
    state.counters["joints"] = model_->num_joints();
  }

  void RunForwardKinematicsAndTipJacobian(benchmark::State& state) {
    for (auto _ : state) {
      ForwardKinematics(*model_, *data_, q_);
      FrameJacobian(*model_, *data_, model_->tip_frame(), J_);
      benchmark::DoNotOptimize(J_.data());
      benchmark::ClobberMemory();
    }
    state.counters["joints"] = model_->num_joints();
  }

  void RunAnalyticGradient(benchmark::State& state) {
    for (auto _ : state) {
      benchmark::DoNotOptimize(AnalyticGradient(q_));
      benchmark::DoNotOptimize(gradient_.data());
      benchmark::ClobberMemory();
    }
    state.counters["joints"] = model_->num_joints();
  }

  void RunFiniteDifferenceGradient(benchmark::State& state) {
    VectorX fd_gradient = VectorX::Zero(model_->num_joints());
    for (auto _ : state) {
      FiniteDifferenceGradient(q_, fd_gradient);
      benchmark::DoNotOptimize(fd_gradient.data());
      benchmark::ClobberMemory();
    }
    // Sanity: the two gradients agree (reported, not timed).
    AnalyticGradient(q_);
    state.counters["joints"] = model_->num_joints();
    state.counters["max_abs_diff_vs_analytic"] = (fd_gradient - gradient_).cwiseAbs().maxCoeff();
  }

 private:
  std::string file_;
  std::unique_ptr<Model> model_;
  std::unique_ptr<Data> data_;
  std::unique_ptr<ManipulabilityWorkspace> workspace_;
  VectorX q_, gradient_;
  Matrix6X J_;
};

class Kc1 : public ChainFixture {
 public:
  Kc1() : ChainFixture("kc1.urdf") {}
};
class Kc2 : public ChainFixture {
 public:
  Kc2() : ChainFixture("kc2.urdf") {}
};

BENCHMARK_F(Kc1, ForwardKinematics)(benchmark::State& st) { RunForwardKinematics(st); }
BENCHMARK_F(Kc1, ForwardKinematicsTipJacobian)(benchmark::State& st) {
  RunForwardKinematicsAndTipJacobian(st);
}
BENCHMARK_F(Kc1, ManipulabilityGradientAnalytic)(benchmark::State& st) { RunAnalyticGradient(st); }
BENCHMARK_F(Kc1, ManipulabilityGradientCentralDifference)(benchmark::State& st) {
  RunFiniteDifferenceGradient(st);
}

BENCHMARK_F(Kc2, ForwardKinematics)(benchmark::State& st) { RunForwardKinematics(st); }
BENCHMARK_F(Kc2, ForwardKinematicsTipJacobian)(benchmark::State& st) {
  RunForwardKinematicsAndTipJacobian(st);
}
BENCHMARK_F(Kc2, ManipulabilityGradientAnalytic)(benchmark::State& st) { RunAnalyticGradient(st); }
BENCHMARK_F(Kc2, ManipulabilityGradientCentralDifference)(benchmark::State& st) {
  RunFiniteDifferenceGradient(st);
}

}  // namespace
}  // namespace rcmik

BENCHMARK_MAIN();
