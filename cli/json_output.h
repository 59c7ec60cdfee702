// Eigen -> JSON: vectors as lists, matrices as lists of rows.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

#include "rcmik/kinematics/types.h"

namespace rcmik::cli {

inline nlohmann::ordered_json VectorJson(const Eigen::Ref<const VectorX>& v) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) list.push_back(v[i]);
  return list;
}

inline nlohmann::ordered_json MatrixJson(const Eigen::Ref<const MatrixX>& M) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) rows.push_back(VectorJson(M.row(r).transpose()));
  return rows;
}

// The clearance keys of `track`'s and `ik`'s summaries (with a distance task
// or constraint): the smallest clearance (m; null if no point has one) and the
// points more than the tolerance inside a constraint.
inline void AddClearanceJson(nlohmann::ordered_json& j, double min_clearance_m, int violations) {
  j["min_clearance_m"] = std::isfinite(min_clearance_m) ? nlohmann::ordered_json(min_clearance_m)
                                                        : nlohmann::ordered_json(nullptr);
  j["clearance_violations"] = violations;
}

}  // namespace rcmik::cli
