// The machine and build a result was measured on (summary.json "machine").
#pragma once

#include <nlohmann/json.hpp>

namespace rcmik::cli {

// host, cpu, cores, os, compiler, build_type, flags and the versions of the
// libraries rcmik links (Eigen, Ceres, NLopt, Ipopt, urdfdom, yaml-cpp).
nlohmann::ordered_json MachineJson();

}  // namespace rcmik::cli
