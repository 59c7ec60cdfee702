// Generated, reproducible RCM scenarios for `rcmik suite` (docs/suite.md
// "Families"): every case is a function of the suite seed, the robot, the
// family and the case index only, and is written out as an ordinary scenario
// file (docs/scenarios.md) that `rcmik track --scenario` reruns exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rcmik/kinematics/types.h"
#include "suite/suite_file.h"

namespace rcmik::suite {

// One case of a suite: robot x family x index.
struct CaseSpec {
  std::string id;  // "<robot>-<family>-<index, 3 digits>"
  int robot = 0;   // index into SuiteSpec::robots
  Family family = Family::kRcmHelix;
  int index = 0;
  std::uint32_t seed = 0;  // CaseSeed
};

// FNV-1a (32 bit) of "<suite seed>/<robot>/<family>/<index>": a case's seed
// does not depend on which other robots, families or cases the suite has.
std::uint32_t CaseSeed(std::uint32_t suite_seed, const std::string& robot, Family family,
                       int index);

// Every case, robots outermost, then families, then the index (0 .. cases-1).
std::vector<CaseSpec> EnumerateCases(const SuiteSpec& spec, int cases);

// A generated scenario, in the terms of the scenario file.
struct GeneratedCase {
  std::string description;
  std::vector<std::string> comments;  // how it was generated (the sampled values)
  std::string urdf, base, tip;
  std::vector<std::string> joint_names;
  std::optional<Vector3> trocar;  // with an RCM
  std::string shaft_from, shaft_to;
  VectorX q0;
  bool common_seeding = false;  // seeding: common
  // Path: helix / lissajous with a constant orientation, or csv targets.
  std::string path_type;  // "helix", "lissajous" or "csv"
  Vector3 center = Vector3::Zero();
  double radius = 0.0;
  Vector3 amplitudes = Vector3::Zero();
  int points = 0;
  Matrix3 orientation = Matrix3::Identity();
  std::vector<Pose> targets;                           // csv
  std::vector<std::pair<std::string, double>> solver;  // solver: keys
  std::string variant;  // conflict: "orientation" or "reach"; "" otherwise
};

// Generation constants (docs/suite.md "Families").
struct GeneratorConstants {
  static constexpr double kConfigSpread = 0.5;            // q = start + 0.5 (q_rand - start)
  static constexpr double kMinManipulabilityRatio = 0.5;  // m(q) >= 0.5 m(start)
  static constexpr int kMaxConfigDraws = 1000;
  static constexpr double kTrocarFractionLow = 0.3, kTrocarFractionHigh = 0.7;
  static constexpr double kSizeLow = 0.005, kSizeHigh = 0.015;  // m: helix radius, Lissajous A, B
  static constexpr double kTargetSpread = 0.25;          // random poses: q0 + 0.25 (q_rand - q0)
  static constexpr int kMaxTargetDraws = 200;            // per target
  static constexpr double kProjectionTolerance = 1e-10;  // m, shaft to trocar after projection
  static constexpr double kConflictAngleLow = 90.0, kConflictAngleHigh = 120.0;  // deg
  static constexpr double kBeyondReach = 1.0;   // m, added along the base-to-tip direction
  static constexpr int kMaxConflictDraws = 10;  // orientations tried before the reach variant
  static constexpr int kConflictRestarts = 7;   // LM attempts: midpoints + 7 restarts
};

// Generates one case. Throws InputError "<suite file>: robots[i] (<name>): ..."
// if no configuration satisfying the family's conditions is found.
GeneratedCase GenerateCase(const SuiteSpec& spec, const CaseSpec& c);

// Writes dir/scenario.yaml (and dir/targets.csv for csv targets), numbers with
// 17 significant digits; returns the scenario file's path.
std::string WriteCaseFiles(const GeneratedCase& generated, const std::string& dir);

}  // namespace rcmik::suite
