// `rcmik track` and `rcmik solvers`; RunTrackScenario is also the one code
// path of every run of `rcmik compare`.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rcmik/solvers/tracking.h"

namespace rcmik::cli {

struct TrackArguments {
  std::string scenario;        // scenario file
  std::string solver;          // registered name
  std::string manipulability;  // "on", "off" or "" (the scenario's setting)
  std::optional<int> points;   // overrides the scenario's N; must be >= 1
  std::string out;             // directory for points.csv and geometry.csv ("" = none)
};

// The summary object of one run, as `rcmik track` prints it: the TrackSummary
// fields (`converged` and `fallback` counted apart) plus `statuses` (the
// number of points per SolveStatus, every status listed) and
// `first_unconverged` (index of the first point whose status is not
// `converged`, a `fallback` point included; -1 if none).
nlohmann::ordered_json SummaryJson(const TrackResult& result);

// Loads a scenario with the command line's point count (UsageError if < 1).
ScenarioInstance LoadTrackScenario(const std::string& file, std::optional<int> points);

// "on" / "off" -> true / false, "" -> nullopt; UsageError otherwise.
std::optional<bool> ParseOnOff(const std::string& text, const std::string& option);

// One run: sets up `solver` (UsageError if unknown) on the instance, with
// `manipulability` overriding the scenario's setting, tracks the path and,
// if `out` is not empty, writes out/points.csv (WritePointsCsv) and
// out/geometry.csv (WriteGeometryCsv).
// With `start`, the path starts there (TrackPath's overload: the scenario's
// StartConfiguration, computed once by compare and suite for all their runs).
TrackResult RunTrackScenario(const ScenarioInstance& instance, const std::string& solver,
                             std::optional<bool> manipulability, const std::string& out,
                             const VectorX* start = nullptr);

// Empty if `solver` takes the scenario, else why not: the InputError of
// SetupForScenario (e.g. a solver without inequalities on a distance
// constraint, an NLP with more equality rows than joints). The solver is
// only set up here; a run sets up its own. `rcmik compare` and `rcmik
// suite` report such runs as refused and go on.
std::string SetupRefusal(const ScenarioInstance& instance, const std::string& solver,
                         bool manipulability);

// geometry.csv, one row per path point, positions in the base frame (m):
// index,target_x,target_y,target_z,tip_x,tip_y,tip_z and, with an RCM,
// pre_x,pre_y,pre_z,post_x,post_y,post_z (the shaft ends p_pre, p_post at the
// solved q), rcm_x,rcm_y,rcm_z (p_rcm), trocar_x,trocar_y,trocar_z and
// shaft_fraction (where p_rcm lies on the shaft line: 0 at p_pre, 1 at p_post;
// rcm_* and shaft_fraction empty where the shaft frames coincide and the RCM
// is undefined).
void WriteGeometryCsv(const ScenarioInstance& instance, const TrackResult& result,
                      std::ostream& out);

// `rcmik track`: LoadTrackScenario + RunTrackScenario.
TrackResult RunTrack(const TrackArguments& args);

void PrintSolvers(std::ostream& out);

}  // namespace rcmik::cli
