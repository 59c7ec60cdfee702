// Eigen -> JSON: vectors as lists, matrices as lists of rows.
#pragma once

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

}  // namespace rcmik::cli
