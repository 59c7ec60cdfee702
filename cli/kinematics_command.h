// `rcmik kinematics`: a JSON report of one configuration of one chain.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

namespace rcmik::cli {

struct KinematicsArguments {
  std::string urdf;
  std::string base;
  std::string tip;
  std::string q;                      // "v1,v2,..." in chain order
  std::optional<std::string> trocar;  // "x,y,z" in the base frame, metres
  std::string shaft_from;             // link of p_pre
  std::string shaft_to;               // link of p_post
};

// Prints one JSON object to `out`. Throws UsageError / InputError.
void RunKinematics(const KinematicsArguments& args, std::ostream& out);

}  // namespace rcmik::cli
