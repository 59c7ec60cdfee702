// A scenario file (YAML) states everything about one run: the chain, the RCM,
// the start (q0, or `start: auto`), the path and the solver settings.
// docs/scenarios.md documents the keys.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/path.h"
#include "rcmik/problems/settings.h"
#include "rcmik/problems/stack.h"
#include "rcmik/tasks/task_registry.h"

namespace rcmik {

struct ChainSpec {
  std::string urdf;  // absolute path (relative paths in the file are resolved against it)
  std::string base;  // base link
  std::string tip;   // tip (end-effector) link
};

// A trocar that moves with the patient (key `rcm.motion`): at path point i
// it is at trocar + amplitude sin(2 pi i / period).
struct TrocarMotion {
  Vector3 amplitude = Vector3::Zero();  // m, base frame
  double period = 1.0;                  // path points, > 0
};

struct RcmSpec {
  Vector3 trocar = Vector3::Zero();    // m, base frame
  std::string shaft_from;              // link of p_pre
  std::string shaft_to;                // link of p_post
  std::optional<TrocarMotion> motion;  // absent: a fixed trocar

  // The trocar at path point i (the fixed trocar without a motion).
  Vector3 TrocarAt(int i) const;
};

// Where every solver starts the path (key `start`, docs/scenarios.md).
enum class StartMode {
  kQ0,          // `q0`: from q0, the paper's protocol (the default with q0)
  kFirstPoint,  // `first_point`: from one common solve of the first path point
                // from q0 (rcmik/solvers/tracking.h StartConfiguration)
  kAuto,        // `auto` (the default without q0; q0 must then be absent): the
                // first path point solved from the joint-range midpoints and
                // seeded restarts (StartConfiguration, rcmik/solvers/start_search.h)
};

// How TrackPath seeds each path point after the first (key `seeding`).
enum class SeedingMode {
  kPrevious,   // `previous` (the default): the last converged or fallback solution
  kCommon,     // `common`: every point from the start configuration (independent
               // targets, e.g. TRAC-IK-style random poses)
  kPredicted,  // `predicted`: from the last solution plus the task-space part of
               // the last motion (rcmik/solvers/seed_predictor.h), after two
               // consecutive points met the tolerances; else as `previous`
};

// The default and the largest accepted `retry_seeds`.
inline constexpr int kDefaultRetrySeeds = 8;
inline constexpr int kMaxRetrySeeds = 64;

struct Scenario {
  std::string name;         // file name without extension
  std::string file;         // the scenario file, as given to LoadScenario
  std::string description;  // optional free text (key `description`)
  ChainSpec chain;
  std::optional<RcmSpec> rcm;  // absent: unconstrained
  VectorX q0;                  // chain order; empty when the file has none (start: auto)
  StartMode start = StartMode::kQ0;
  SeedingMode seeding = SeedingMode::kPrevious;
  // Key `retry_seeds`: a point that fails against the joint limits right
  // after converged points is solved again from the converged q of up to
  // this many earlier points (TrackPath, rcmik/solvers/tracking.h); 0: never.
  int retry_seeds = kDefaultRetrySeeds;
  PathSpec path;
  SolverSettings solver;
  // Key `tasks`: priority levels, highest first (empty: each solver's
  // arrangement of the paper's tasks, rcmik/problems/stack.h); key `constraints`:
  // inequalities held at every level.
  std::vector<std::vector<TaskSpec>> tasks;
  std::vector<TaskSpec> constraints;
};

// Parses and validates a scenario file, including against the chain's URDF
// (link names, q0 size and limits). Throws InputError naming the file and key
// on a missing file, unknown or missing keys, wrong types, non-finite numbers,
// empty or one-point paths, non-rotation orientations (tolerance 1e-6), a q0
// of the wrong size or outside the limits, a q0 missing with `start: q0` or
// `first_point` or given with `start: auto`, or bad links. Messages read
// "<file>: <key path>: <what is wrong>", e.g. "x.yaml: solver.gains.K_t1:
// expected a number, got 'abc' (line 12)".
Scenario LoadScenario(const std::string& file);

// LoadScenario on YAML text (the Python bindings' scenario_from_dict): `file`
// names the scenario in messages and in Scenario::file (its stem is the
// name); relative paths in the text resolve against `base_dir` ("" = the
// current directory). The same keys, checks and messages as a file.
Scenario ScenarioFromYaml(const std::string& text, const std::string& file,
                          const std::string& base_dir);

// A scenario with its model, RCM geometry and path, ready to run.
struct ScenarioInstance {
  Scenario scenario;
  Model model;
  std::optional<RcmGeometry> rcm;
  std::vector<Pose> path;
};

// The stack a solver with default layout `layout` runs on this scenario:
// nullopt without `tasks` and `constraints` (the solver's own default);
// with `tasks`, those levels; with only `constraints`, the paper's tasks in
// `layout` plus the constraints. Throws InputError naming the file and entry.
std::optional<Stack> ScenarioStack(const ScenarioInstance& instance, StackLayout layout);

// The same stack from YAML text: `tasks` and `constraints` are what a
// scenario file's keys of those names hold (e.g. "[[rcm], [position]]"; an
// empty text gives none), built for context's chain and shaft links (empty
// without an RCM) with the gains and tolerances of `settings`; `layout` as
// in ScenarioStack. For the command line's `ik --tasks / --constraints` and
// the Python Solver. Throws InputError with the scenario file's messages,
// naming the text's source and the entry (e.g. "--tasks: tasks[1][0]: ...").
std::optional<Stack> StackFromYaml(const std::string& tasks, const std::string& constraints,
                                   const TaskBuildContext& context, const SolverSettings& settings,
                                   StackLayout layout, const std::string& tasks_source,
                                   const std::string& constraints_source);

// The most path points a scenario may ask for (path.points, --points).
inline constexpr int kMaxPathPoints = 1000000;

// Loads the model, builds the RCM geometry and the path (MakePath with
// `points_override`, 0 for the file's own, at most kMaxPathPoints). Validates the scenario again
// (it may have been built or edited in code), with the same InputError messages as LoadScenario.
ScenarioInstance InstantiateScenario(const Scenario& scenario, int points_override = 0);

}  // namespace rcmik
