// `rcmik track` and `rcmik solvers`.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>

#include "solvers/tracking.h"

namespace rcmik::cli {

struct TrackArguments {
  std::string scenario;        // scenario file
  std::string solver;          // registered name
  std::string manipulability;  // "on", "off" or "" (the scenario's setting)
  int points = 0;              // > 0 overrides the scenario's N
  std::string out;             // directory for points.csv ("" = none)
};

// The summary object of one run, as `rcmik track` prints it.
nlohmann::ordered_json SummaryJson(const TrackSummary& summary);

// Runs one scenario with one solver; writes out/points.csv if `out` is set;
// returns the summary. Throws UsageError / InputError.
TrackResult RunTrack(const TrackArguments& args);

void PrintSolvers(std::ostream& out);

}  // namespace rcmik::cli
