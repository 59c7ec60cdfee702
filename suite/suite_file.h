// Suite files (data/suites/*.yaml): which robots, which scenario families,
// how many cases, the seed and the solver settings of `rcmik suite`
// (docs/suite.md lists the keys).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rcmik/kinematics/types.h"

namespace rcmik::suite {

// The scenario families (docs/suite.md "Families").
enum class Family { kRcmHelix, kRcmLissajous, kFreeLissajous, kRcmRandomPoses, kConflict };

// "rcm_helix", "rcm_lissajous", "free_lissajous", "rcm_random_poses", "conflict".
std::string ToString(Family family);
std::vector<Family> AllFamilies();
// Throws InputError "<where>: unknown family '<name>' (expected ...)".
Family ParseFamily(const std::string& name, const std::string& where);

// One robot of the suite: its chain, shaft and nominal start.
struct RobotSpec {
  std::string name;
  std::string urdf;  // absolute, normalised (relative paths resolved against the suite file)
  std::string base, tip;
  std::string shaft_from, shaft_to;  // the shaft frames (p_pre, p_post)
  VectorX start;                     // nominal start, chain order, within the limits
};

// Solver settings written into every generated scenario's `solver:` section;
// a key left out is not written (rcmik's default, rcmik/problems/settings.h).
struct SuiteSolverKeys {
  std::vector<std::pair<std::string, double>> numbers;  // dt, max_error, ... in file order
};

// The most cases per robot and family (the file's `cases`, --cases).
inline constexpr int kMaxSuiteCases = 100000;

struct SuiteSpec {
  std::string file;  // as given
  std::string description;
  std::uint32_t seed = 1;
  int cases = 10;                    // per robot and family
  int points = 20;                   // path points (targets for rcm_random_poses) per case
  std::vector<std::string> solvers;  // empty: every registered solver
  std::vector<Family> families;      // default: all five
  std::vector<RobotSpec> robots;
  SuiteSolverKeys solver;
};

// Parses and validates a suite file, including every robot's URDF, links and
// start. Throws InputError "<file>: <key path>: <what is wrong>" (with the
// YAML line where known).
SuiteSpec LoadSuiteFile(const std::string& file);

}  // namespace rcmik::suite
