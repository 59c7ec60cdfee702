// NominalConfiguration and JointSampler (rcmik/problems/joint_sampler.h): range
// midpoints, sampling intervals within the limits (one turn for continuous
// and very wide revolute joints), the same sequence for a seed on every
// standard library, another sequence for another seed.
#include "rcmik/problems/joint_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace rcmik {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A chain with one joint of every kind the sampler treats differently.
std::string Urdf() {
  std::string xml = R"(<robot name="r"><link name="l0"/>)";
  const struct {
    const char* type;
    const char* limit;  // empty: none (continuous)
  } joints[] = {
      {"continuous", ""},
      {"revolute", R"(lower="-12.566370614359172" upper="12.566370614359172")"},  // +-4 pi
      {"revolute", R"(lower="0.2" upper="1.0")"},
      {"revolute", R"(lower="0" upper="9.42477796076938")"},  // [0, 3 pi]
      {"prismatic", R"(lower="0.0" upper="0.1")"},
  };
  int i = 0;
  for (const auto& j : joints) {
    const std::string parent = "l" + std::to_string(i), child = "l" + std::to_string(i + 1);
    xml += "<link name=\"" + child + "\"/><joint name=\"j" + std::to_string(i) + "\" type=\"" +
           j.type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
           "\"/><origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>" +
           (j.limit[0] != '\0' ? std::string("<limit ") + j.limit + " effort=\"0\" velocity=\"1\"/>"
                               : std::string()) +
           "</joint>";
    ++i;
  }
  return xml + "</robot>";
}

Model TestModel() { return Model::FromUrdfString(Urdf(), "l0", "l5"); }

TEST(NominalConfiguration, IsTheRangeMidpointOrZero) {
  const Model model = TestModel();
  ASSERT_EQ(model.num_joints(), 5);
  ASSERT_FALSE(std::isfinite(model.joints()[0].lower));  // continuous
  const VectorX q = NominalConfiguration(model);
  EXPECT_EQ(q[0], 0.0);  // continuous
  EXPECT_EQ(q[1], 0.0);  // +-4 pi
  EXPECT_DOUBLE_EQ(q[2], 0.6);
  EXPECT_DOUBLE_EQ(q[3], 1.5 * kPi);
  EXPECT_DOUBLE_EQ(q[4], 0.05);
}

TEST(JointSampler, IntervalsLieWithinTheLimitsAndSpanOneTurnAtMost) {
  const Model model = TestModel();
  const JointSampler sampler(model);
  const VectorX& lo = sampler.sampling_lower();
  const VectorX& hi = sampler.sampling_upper();
  EXPECT_DOUBLE_EQ(lo[0], -kPi);
  EXPECT_DOUBLE_EQ(hi[0], kPi);
  EXPECT_DOUBLE_EQ(lo[1], -kPi);
  EXPECT_DOUBLE_EQ(hi[1], kPi);
  EXPECT_EQ(lo[2], 0.2);
  EXPECT_EQ(hi[2], 1.0);
  EXPECT_DOUBLE_EQ(lo[3], 0.5 * kPi);
  EXPECT_DOUBLE_EQ(hi[3], 2.5 * kPi);
  EXPECT_EQ(lo[4], 0.0);
  EXPECT_EQ(hi[4], 0.1);
}

TEST(JointSampler, SamplesAreWithinTheLimitsAndCoverTheIntervals) {
  const Model model = TestModel();
  JointSampler sampler(model, 7);
  const int n = model.num_joints();
  const double inf = std::numeric_limits<double>::infinity();
  VectorX min = VectorX::Constant(n, inf), max = VectorX::Constant(n, -inf);
  for (int k = 0; k < 2000; ++k) {
    const VectorX q = sampler.Next();
    ASSERT_EQ(q.size(), n);
    ASSERT_TRUE(q.allFinite());
    ASSERT_TRUE((q.array() >= model.lower_limits().array()).all()) << q.transpose();
    ASSERT_TRUE((q.array() <= model.upper_limits().array()).all()) << q.transpose();
    ASSERT_TRUE((q.array() >= sampler.sampling_lower().array()).all()) << q.transpose();
    ASSERT_TRUE((q.array() <= sampler.sampling_upper().array()).all()) << q.transpose();
    min = min.cwiseMin(q);
    max = max.cwiseMax(q);
  }
  // 2000 uniform draws: each end of every interval is approached within 1%.
  const VectorX width = sampler.sampling_upper() - sampler.sampling_lower();
  EXPECT_TRUE(((min - sampler.sampling_lower()).array() < 0.01 * width.array()).all());
  EXPECT_TRUE(((sampler.sampling_upper() - max).array() < 0.01 * width.array()).all());
}

TEST(JointSampler, IsDeterministicForASeedAndDiffersForAnother) {
  const Model model = TestModel();
  JointSampler a(model, 42), b(model, 42), c(model, 43);
  bool differs = false;
  for (int k = 0; k < 10; ++k) {
    const VectorX qa = a.Next(), qb = b.Next(), qc = c.Next();
    EXPECT_EQ(qa, qb);
    differs = differs || qa != qc;
  }
  EXPECT_TRUE(differs);
  // The default seed is the documented one.
  JointSampler d(model), e(model, JointSampler::kDefaultSeed);
  EXPECT_EQ(d.Next(), e.Next());
}

// The mapping of raw draws is fixed here, not by std::uniform_real_distribution:
// these are the reference genrand_res53 values of MT19937 (seed 5489, the
// engine's default: 0.8147236863931789; seed 1: 0.417022004702574).
TEST(JointSampler, UnitIsThePortable53BitMapping) {
  std::mt19937 engine;  // seed 5489
  EXPECT_EQ(JointSampler::Unit(engine), 0.8147236863931789);
  std::mt19937 seeded(1);
  EXPECT_EQ(JointSampler::Unit(seeded), 0.417022004702574);
  // So the first sample of the default sampler is fixed too (joint 0 in [-pi, pi]).
  const Model model = TestModel();
  JointSampler sampler(model);
  EXPECT_DOUBLE_EQ(sampler.Next()[0], -kPi + 0.417022004702574 * 2.0 * kPi);
}

}  // namespace
}  // namespace rcmik
