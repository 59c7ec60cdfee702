#include "rcmik/problems/joint_sampler.h"

#include <algorithm>
#include <cmath>

namespace rcmik {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Nominal(const Joint& joint) {
  const double c = std::isfinite(joint.lower) && std::isfinite(joint.upper)
                       ? 0.5 * (joint.lower + joint.upper)
                       : 0.0;
  return std::clamp(c, joint.lower, joint.upper);
}

}  // namespace

VectorX NominalConfiguration(const Model& model) {
  VectorX q(model.num_joints());
  for (int i = 0; i < model.num_joints(); ++i) q[i] = Nominal(model.joints()[i]);
  return q;
}

JointSampler::JointSampler(const Model& model, std::uint32_t seed)
    : engine_(seed), lower_(model.num_joints()), upper_(model.num_joints()) {
  for (int i = 0; i < model.num_joints(); ++i) {
    const Joint& joint = model.joints()[i];
    const double c = Nominal(joint);
    const double half = joint.type == JointType::kPrismatic ? kPrismaticSpan : kPi;
    if (joint.type == JointType::kPrismatic) {
      lower_[i] = std::isfinite(joint.lower) ? joint.lower : c - half;
      upper_[i] = std::isfinite(joint.upper) ? joint.upper : c + half;
    } else {
      lower_[i] = std::max(joint.lower, c - half);
      upper_[i] = std::min(joint.upper, c + half);
    }
  }
}

double JointSampler::Unit(std::mt19937& engine) {
  const std::uint32_t a = static_cast<std::uint32_t>(engine()) >> 5;  // 27 bits
  const std::uint32_t b = static_cast<std::uint32_t>(engine()) >> 6;  // 26 bits
  return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) *
         (1.0 / 9007199254740992.0);  // (a 2^26 + b) / 2^53
}

VectorX JointSampler::Next() {
  VectorX q(lower_.size());
  Next(q);
  return q;
}

void JointSampler::Next(Eigen::Ref<VectorX> q) {
  for (Eigen::Index i = 0; i < lower_.size(); ++i) {
    const double u = Unit(engine_);
    q[i] = std::min(lower_[i] + u * (upper_[i] - lower_[i]), upper_[i]);
  }
}

}  // namespace rcmik
