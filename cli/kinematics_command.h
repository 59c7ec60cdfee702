// `rcmik kinematics`: a JSON report of one configuration of one chain.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rcmik/kinematics/model.h"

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

// The shaft and trocar of the report's `rcm` object.
struct KinematicsRcm {
  Vector3 trocar = Vector3::Zero();  // base frame, m
  std::string shaft_from;            // link of p_pre
  std::string shaft_to;              // link of p_post
};

// The object `rcmik kinematics` prints (README): joints, position, rotation,
// jacobian, manipulability, manipulability_gradient and, with `rcm`, the rcm
// object; also what the Python bindings' kinematics() returns. `q` has
// model.num_joints() values. Throws InputError for an unknown shaft link,
// UsageError if the shaft's origins coincide at q.
nlohmann::ordered_json KinematicsJson(const Model& model, const Eigen::Ref<const VectorX>& q,
                                      const std::optional<KinematicsRcm>& rcm);

// Prints one JSON object to `out`. Throws UsageError / InputError.
void RunKinematics(const KinematicsArguments& args, std::ostream& out);

}  // namespace rcmik::cli
