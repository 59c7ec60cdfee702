// `rcmik ik`: independent target poses, each solved from its own seed (or the
// nominal configuration) within a time budget, by default with ceres_restart
// (the most reliable within 5 ms as measured, docs/global_ik.md; hqp_restart
// in a build without Ceres).
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rcmik/config.h"
#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/solvers/solver.h"

namespace rcmik::cli {

// The default --solver, chosen by measurement (docs/global_ik.md).
#if RCMIK_HAVE_CERES
inline constexpr const char* kDefaultIkSolver = "ceres_restart";
#else
inline constexpr const char* kDefaultIkSolver = "hqp_restart";
#endif

struct IkArguments {
  std::string urdf, base, tip;
  std::string targets;  // CSV: x,y,z,qw,qx,qy,qz per line (header allowed)
  std::string seeds;    // CSV: n joint values per line ("" = nominal)
  std::string solver = kDefaultIkSolver;
  double max_time_ms = 5.0;           // per target, wall clock (> 0)
  double tolerance = 1e-5;            // pose error |log6| and, with a trocar, RCM error (m)
  std::optional<std::string> trocar;  // "x,y,z" in the base frame, metres
  std::string shaft_from, shaft_to;   // links of p_pre and p_post
  // The task stack and constraints as a scenario file's `tasks:` and
  // `constraints:` values (YAML, e.g. "[[rcm], [position]]"; "" = the
  // solver's arrangement of the paper's tasks), and "on"/"off" for the
  // manipulability optimisation ("" = off).
  std::string tasks, constraints, manipulability;
  std::string out;  // directory for results.csv ("" = none)
};

struct IkRecord {
  int index = 0;
  SolveStatus status = SolveStatus::kNumericalError;
  double solve_us = 0.0;
  int restarts = 0;
  double pose_error = 0.0, rcm_error_m = 0.0, manipulability = 0.0;
  // Where the RCM lies on the shaft (0 at p_pre, 1 at p_post; outside [0, 1]
  // beyond the shaft's ends, which no task constrains), by forward
  // kinematics of q; NaN without a trocar or where the shaft is undefined.
  double shaft_fraction = std::numeric_limits<double>::quiet_NaN();
  // The smallest clearance over the stack's distance tasks and constraints
  // at q (distance minus min, m; negative: violated; SolveResult::min_clearance),
  // +inf without any.
  double min_clearance_m = std::numeric_limits<double>::infinity();
  VectorX q;
};

struct IkRun {
  std::string solver;
  bool has_clearance = false;  // the stack has a distance task or constraint
  double tolerance = 0.0;      // --tolerance, which a solved target meets
  std::vector<IkRecord> records;
};

// Reads the seeds CSV: one line of `model.num_joints()` values per target
// (a first line without numbers is a header; blank and '#' lines skipped).
// Throws InputError naming the file and line for a wrong count, a
// non-number, a non-finite value, a value outside the joint limits (naming
// the joint) or, with `rcm`, a seed at which the shaft frames coincide (the
// RCM undefined there: no solver could take a step), and for a number of
// lines other than `targets`.
std::vector<VectorX> ReadSeedsCsv(const std::string& file, const Model& model, int targets,
                                  const std::optional<RcmGeometry>& rcm = std::nullopt);

// Where the RCM lies on the shaft at q (0 at p_pre, 1 at p_post; IkRecord),
// by forward kinematics: NaN without `rcm`, for a non-finite q or where the
// shaft is undefined. Allocates (results, not a control loop).
double ShaftFractionAt(const Model& model, const std::optional<RcmGeometry>& rcm, const VectorX& q);

// "the shaft frames' origins coincide at this seed ..." if `rcm` is given
// and its shaft line is undefined at q (the seeds file's message, and the
// Python Solver's), else empty.
std::string UndefinedShaftAt(const Model& model, const std::optional<RcmGeometry>& rcm,
                             const VectorX& q);

// Loads the chain, targets and seeds and solves every target. Throws
// UsageError (bad flag value: budget or tolerance not > 0, unknown solver,
// trocar without shaft links, a stack the solver cannot take) or InputError
// (URDF, CSV files, --tasks / --constraints entries, a seed at which the
// shaft frames coincide).
IkRun RunIk(const IkArguments& args);

// The summary `rcmik ik` prints: solver, targets, solved (converged or
// fallback: both meet the tolerances by forward kinematics), success_rate,
// statuses (every status listed), solve_us {mean, median, p95, max},
// restarts {mean, max}; with a distance task or constraint also
// min_clearance_m (the smallest over the targets, m) and clearance_violations
// (targets more than the tolerance inside one), as track's summary.
nlohmann::ordered_json IkSummaryJson(const IkRun& run);

// results.csv: index,status,solve_us,restarts,pose_error,rcm_error_m,
// manipulability,shaft_fraction (empty without a trocar),min_clearance_m
// (empty without a distance task or constraint),q_1..q_n.
void WriteIkResultsCsv(const IkRun& run, std::ostream& out);

}  // namespace rcmik::cli
