// Configurations to start an IK solve from when none is given: the nominal
// configuration of a chain (the middle of every joint range) and seeded,
// portable pseudo-random configurations within the joint limits. Used by
// `start: auto` (rcmik/solvers/start_search.h) and meant for any other restart
// scheme, so that every restart in rcmik samples the same way.
#pragma once

#include <cstdint>
#include <random>

#include "rcmik/kinematics/model.h"

namespace rcmik {

// The middle of every joint's range, in chain order: (lower + upper) / 2 for a
// joint with two finite limits (0 for a symmetric range such as +-4 pi), 0 for
// a joint with an infinite limit (continuous joints), clamped into the range.
VectorX NominalConfiguration(const Model& model);

// Seeded pseudo-random configurations, each joint uniform in its sampling
// interval (SamplingLower/SamplingUpper), which lies within the joint limits:
//  - revolute and continuous joints: the limits intersected with
//    [c - pi, c + pi], c the nominal value; a continuous joint (or a range of
//    2 pi or more) is sampled over one full turn, [-pi, pi] for c = 0;
//  - prismatic joints: their limits, an infinite limit replaced by
//    c -+ kPrismaticSpan.
// The sequence depends only on the model's limits and the seed: std::mt19937
// (whose output the C++ standard fixes) with its raw 32-bit draws mapped to
// [0, 1) by Unit below, not by std::uniform_real_distribution (which differs
// between standard libraries). Joints are drawn in chain order, two draws each.
class JointSampler {
 public:
  static constexpr std::uint32_t kDefaultSeed = 1;
  static constexpr double kPrismaticSpan = 1.0;  // m, each side of c, for an unlimited prismatic

  explicit JointSampler(const Model& model, std::uint32_t seed = kDefaultSeed);

  // The next configuration (model.num_joints() values).
  VectorX Next();
  void Next(Eigen::Ref<VectorX> q);

  const VectorX& sampling_lower() const { return lower_; }
  const VectorX& sampling_upper() const { return upper_; }

  // A double uniform in [0, 1) with 53 random bits, from two 32-bit draws
  // (the top 27 and 26 bits, as in the reference genrand_res53).
  static double Unit(std::mt19937& engine);

 private:
  std::mt19937 engine_;
  VectorX lower_, upper_;
};

}  // namespace rcmik
