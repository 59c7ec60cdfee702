// Scenario files: parsing (yaml-cpp) and validation. Every InputError reads
// "<scenario file>: <key path>: <what is wrong>" (docs/scenarios.md).
#include "rcmik/problems/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/joint_sampler.h"
#include "rcmik/problems/number.h"

namespace rcmik {
namespace {

namespace fs = std::filesystem;

// Largest N accepted for a generated path (guards against typos like 1e9).

// The name used in messages for a scenario that did not come from a file.
std::string SourceName(const Scenario& scenario) {
  return scenario.file.empty() ? std::string("<scenario>") : scenario.file;
}

[[noreturn]] void Fail(const std::string& source, const std::string& key,
                       const std::string& message) {
  throw InputError(source + ": " + (key.empty() ? std::string() : key + ": ") + message);
}

// Resolves `path` against `dir` unless it is absolute.
std::string ResolvePath(const fs::path& dir, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  return fs::absolute(dir / p).lexically_normal().string();
}

// Frobenius norm of R^T R - I, or a negative determinant: not a rotation.
std::string CheckRotation(const Matrix3& R) {
  if (!R.allFinite()) return "has a non-finite entry";
  if (!IsRotation(R)) {
    return "is not a rotation matrix (|R^T R - I| = " + FormatNumber(OrthonormalityDefect(R)) +
           ", det = " + FormatNumber(R.determinant()) +
           "; rows are [[r00, r01, r02], [r10, r11, r12], " + "[r20, r21, r22]], tolerance " +
           FormatNumber(kRotationTolerance) + ")";
  }
  return {};
}

// ---- YAML reading: one Reader per file, every value read through it. ----

// The keys a `tasks:` or `constraints:` entry may have (each type reads some:
// TaskKeys).
const std::vector<std::string>& TaskSpecKeys() {
  static const std::vector<std::string> keys = {"type",      "weight", "damper", "frame",
                                                "segment",   "sphere", "plane",  "min",
                                                "reference", "axis"};
  return keys;
}
bool IsTaskKey(const std::string& name) {
  const std::vector<std::string>& keys = TaskSpecKeys();
  return std::find(keys.begin(), keys.end(), name) != keys.end();
}

class Reader {
 public:
  Reader(std::string source, fs::path dir) : source_(std::move(source)), dir_(std::move(dir)) {}

  const std::string& source() const { return source_; }
  const fs::path& dir() const { return dir_; }

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const {
    rcmik::Fail(source_, key, message + Line(node));
  }

  // `node` must be a mapping whose keys are all in `allowed`, none twice.
  // Every key of the mapping is one of `allowed`, once. With `of` (a task
  // type), only the keys no task reads are checked, and named against its.
  void CheckMap(const YAML::Node& node, const std::string& key,
                const std::vector<std::string>& allowed, const std::string& of = "") const {
    if (!node.IsMap()) Fail(node, key, "expected a mapping, got " + Describe(node));
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const YAML::Node& name = entry.first;
      if (!name.IsScalar()) Fail(name, key, "keys must be plain names, got " + Describe(name));
      const std::string full = Join(key, name.Scalar());
      if (!of.empty() && IsTaskKey(name.Scalar())) continue;
      if (std::none_of(allowed.begin(), allowed.end(),
                       [&](const std::string& a) { return name.Scalar() == a; })) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(name, full,
             of.empty() ? "unknown key (expected one of: " + list + ")"
                        : "unknown key (a '" + of + "' task's keys: " + list + ")");
      }
      if (!seen.insert(name.Scalar()).second) Fail(name, full, "duplicate key");
    }
  }

  // A required entry of a mapping.
  YAML::Node Require(const YAML::Node& map, const std::string& key, const char* name) const {
    const YAML::Node node = map[name];
    if (!node.IsDefined()) Fail(map, Join(key, name), "missing required key");
    return node;
  }

  // YAML gives a plain scalar the non-specific tag "?"; a quoted one, "!",
  // and an explicit tag its own (!!str is "tag:yaml.org,2002:str"). Numbers
  // and booleans are plain, or carry the core schema's tag for their kind
  // (!!float or !!int for a number, !!int for an integer, !!bool).
  static bool Plain(const YAML::Node& node) { return node.Tag() == "?"; }
  static bool PlainOr(const YAML::Node& node, std::initializer_list<const char*> kinds) {
    if (Plain(node)) return true;
    for (const char* kind : kinds) {
      if (node.Tag() == std::string("tag:yaml.org,2002:") + kind) return true;
    }
    return false;
  }

  double Number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || !PlainOr(node, {"float", "int"})) {
      Fail(node, key, "expected a number, got " + Describe(node));
    }
    const std::string& text = node.Scalar();
    double value = 0.0;
    if (!ParseNumber(text, value)) Fail(node, key, "expected a number, got '" + text + "'");
    if (!std::isfinite(value)) Fail(node, key, "expected a finite number, got '" + text + "'");
    return value;
  }

  int Integer(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || !PlainOr(node, {"int"})) {
      Fail(node, key, "expected an integer, got " + Describe(node));
    }
    long long value = 0;
    const IntegerText read = ParseInteger(node.Scalar(), value);
    if (read == IntegerText::kNotAnInteger) {
      Fail(node, key, "expected an integer, got '" + node.Scalar() + "'");
    }
    if (read == IntegerText::kOutOfRange || value < std::numeric_limits<int>::min() ||
        value > std::numeric_limits<int>::max()) {
      Fail(node, key, "integer out of range: " + node.Scalar());
    }
    return static_cast<int>(value);
  }

  bool Bool(const YAML::Node& node, const std::string& key) const {
    if (node.IsScalar() && PlainOr(node, {"bool"})) {
      const std::string& t = node.Scalar();
      if (t == "true" || t == "True" || t == "TRUE") return true;
      if (t == "false" || t == "False" || t == "FALSE") return false;
    }
    Fail(node, key, "expected true or false, got " + Describe(node));
  }

  std::string String(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected a string, got " + Describe(node));
    if (node.Scalar().empty()) Fail(node, key, "expected a non-empty string");
    return node.Scalar();
  }

  VectorX Numbers(const YAML::Node& node, const std::string& key, int expected_size = -1) const {
    const std::string what = expected_size < 0
                                 ? std::string("a list of numbers")
                                 : "a list of " + std::to_string(expected_size) + " numbers";
    if (!node.IsSequence()) Fail(node, key, "expected " + what + ", got " + Describe(node));
    if (expected_size >= 0 && static_cast<int>(node.size()) != expected_size) {
      Fail(node, key, "expected " + what + ", got " + std::to_string(node.size()));
    }
    VectorX values(static_cast<Eigen::Index>(node.size()));
    for (std::size_t i = 0; i < node.size(); ++i) {
      values[static_cast<Eigen::Index>(i)] = Number(node[i], Index(key, i));
    }
    return values;
  }

  Vector3 Vector(const YAML::Node& node, const std::string& key) const {
    return Numbers(node, key, 3);
  }

  Matrix3 Matrix(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 3) {
      Fail(node, key,
           "expected 3 rows [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]], got " +
               (node.IsSequence() ? std::to_string(node.size()) + " rows" : Describe(node)));
    }
    Matrix3 M;
    for (std::size_t r = 0; r < 3; ++r) M.row(static_cast<int>(r)) = Vector(node[r], Index(key, r));
    return M;
  }

  std::string File(const YAML::Node& node, const std::string& key) const {
    return ResolvePath(dir_, String(node, key));
  }

  static std::string Join(const std::string& key, const std::string& name) {
    return key.empty() ? name : key + "." + name;
  }

 private:
  static std::string Index(const std::string& key, std::size_t i) {
    return key + "[" + std::to_string(i) + "]";
  }

  static std::string Line(const YAML::Node& node) {
    const YAML::Mark mark = node.Mark();
    if (mark.is_null() || mark.line < 0) return {};
    return " (line " + std::to_string(mark.line + 1) + ")";
  }

  static std::string Describe(const YAML::Node& node) {
    if (!node.IsDefined() || node.IsNull()) return "nothing (null)";
    if (node.IsSequence()) return "a list";
    if (node.IsMap()) return "a mapping";
    if (node.Tag() == "!") return "the string '" + Printable(node.Scalar()) + "' (quoted)";
    if (!Plain(node)) return "'" + Printable(node.Scalar()) + "' tagged " + node.Tag();
    return "'" + Printable(node.Scalar()) + "'";
  }

  // A scalar for a one-line message: bytes outside printable ASCII as \xHH
  // (a binary file read as YAML printed as garbled text), at most 60 shown.
  static std::string Printable(const std::string& text) {
    constexpr std::size_t kShown = 60;
    std::string out;
    for (std::size_t i = 0; i < text.size() && i < kShown; ++i) {
      const auto byte = static_cast<unsigned char>(text[i]);
      if (byte >= 0x20 && byte < 0x7f) {
        out += static_cast<char>(byte);
      } else {
        char escaped[8];
        std::snprintf(escaped, sizeof(escaped), "\\x%02x", byte);
        out += escaped;
      }
    }
    if (text.size() > kShown) out += "... (" + std::to_string(text.size()) + " characters)";
    return out;
  }

  std::string source_;
  fs::path dir_;
};

ChainSpec ReadChain(const Reader& r, const YAML::Node& node) {
  r.CheckMap(node, "chain", {"urdf", "base", "tip"});
  ChainSpec chain;
  chain.urdf = r.File(r.Require(node, "chain", "urdf"), "chain.urdf");
  chain.base = r.String(r.Require(node, "chain", "base"), "chain.base");
  chain.tip = r.String(r.Require(node, "chain", "tip"), "chain.tip");
  return chain;
}

RcmSpec ReadRcm(const Reader& r, const YAML::Node& node) {
  r.CheckMap(node, "rcm", {"trocar", "shaft_from", "shaft_to", "motion"});
  RcmSpec rcm;
  rcm.trocar = r.Vector(r.Require(node, "rcm", "trocar"), "rcm.trocar");
  rcm.shaft_from = r.String(r.Require(node, "rcm", "shaft_from"), "rcm.shaft_from");
  rcm.shaft_to = r.String(r.Require(node, "rcm", "shaft_to"), "rcm.shaft_to");
  if (const YAML::Node motion = node["motion"]; motion.IsDefined() && !motion.IsNull()) {
    r.CheckMap(motion, "rcm.motion", {"amplitude", "period"});
    TrocarMotion m;
    m.amplitude = r.Vector(r.Require(motion, "rcm.motion", "amplitude"), "rcm.motion.amplitude");
    const YAML::Node period = r.Require(motion, "rcm.motion", "period");
    m.period = r.Number(period, "rcm.motion.period");
    if (m.period <= 0.0) r.Fail(period, "rcm.motion.period", "must be > 0 (path points)");
    rcm.motion = m;
  }
  return rcm;
}

// One entry of `tasks` or `constraints`: a type name, or a mapping with
// `type` and the task's fields (docs/scenarios.md "Tasks and constraints").
TaskSpec ReadTaskSpec(const Reader& r, const YAML::Node& node, const std::string& key) {
  TaskSpec spec;
  if (node.IsScalar()) {
    spec.type = r.String(node, key);
    return spec;
  }
  // With a known type, a key no task reads is named against that type's keys.
  // (IsDefined first: yaml-cpp's IsScalar throws on a missing key's node.)
  const bool typed = node.IsMap() && node["type"].IsDefined() && node["type"].IsScalar();
  const std::vector<std::string> keys =
      typed ? TaskKeys(node["type"].Scalar()) : std::vector<std::string>{};
  if (!keys.empty()) r.CheckMap(node, key, keys, /*of=*/node["type"].Scalar());
  r.CheckMap(node, key, TaskSpecKeys());
  spec.type = r.String(r.Require(node, key, "type"), key + ".type");
  // A key of another task type would be ignored: refused, naming the type's keys.
  if (!keys.empty()) {
    for (const auto& entry : node) {
      const std::string& name = entry.first.Scalar();
      if (std::find(keys.begin(), keys.end(), name) != keys.end()) continue;
      std::string list;
      for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
      r.Fail(entry.first, key + "." + name,
             "does not apply to a '" + spec.type + "' task (its keys: " + list + ")");
    }
  }
  if (const YAML::Node v = node["weight"]; v.IsDefined())
    spec.weight = r.Number(v, key + ".weight");
  if (const YAML::Node v = node["damper"]; v.IsDefined())
    spec.damper = r.Number(v, key + ".damper");
  if (const YAML::Node v = node["min"]; v.IsDefined()) spec.min = r.Number(v, key + ".min");
  if (const YAML::Node v = node["frame"]; v.IsDefined()) spec.frame = r.String(v, key + ".frame");
  if (const YAML::Node v = node["segment"]; v.IsDefined()) {
    if (!v.IsSequence() || v.size() != 2) {
      r.Fail(v, key + ".segment", "expected two link names [from, to]");
    }
    if (!spec.frame.empty()) r.Fail(v, key + ".segment", "give frame or segment, not both");
    spec.frame = r.String(v[0], key + ".segment[0]");
    spec.segment_end = r.String(v[1], key + ".segment[1]");
  }
  if (const YAML::Node v = node["sphere"]; v.IsDefined()) {
    r.CheckMap(v, key + ".sphere", {"center", "radius"});
    spec.sphere = Sphere{r.Vector(r.Require(v, key + ".sphere", "center"), key + ".sphere.center"),
                         r.Number(r.Require(v, key + ".sphere", "radius"), key + ".sphere.radius")};
  }
  if (const YAML::Node v = node["plane"]; v.IsDefined()) {
    r.CheckMap(v, key + ".plane", {"point", "normal"});
    spec.plane = HalfSpace{r.Vector(r.Require(v, key + ".plane", "point"), key + ".plane.point"),
                           r.Vector(r.Require(v, key + ".plane", "normal"), key + ".plane.normal")};
  }
  if (const YAML::Node v = node["reference"]; v.IsDefined()) {
    spec.reference = r.Numbers(v, key + ".reference");
  }
  if (const YAML::Node v = node["axis"]; v.IsDefined()) spec.axis_E = r.Vector(v, key + ".axis");
  if (spec.type == "distance" && spec.frame.empty()) {
    r.Fail(node, key, "a distance needs frame: LINK or segment: [LINK, LINK]");
  }
  return spec;
}

std::vector<std::vector<TaskSpec>> ReadTasks(const Reader& r, const YAML::Node& node) {
  if (!node.IsSequence() || node.size() == 0) {
    r.Fail(node, "tasks", "expected a list of levels, each a list of tasks (e.g. [[rcm], [pose]])");
  }
  std::vector<std::vector<TaskSpec>> levels;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string key = "tasks[" + std::to_string(k) + "]";
    const YAML::Node level = node[k];
    if (!level.IsSequence() || level.size() == 0) {
      // A task where a level is due: the list of tasks written flat.
      r.Fail(level, key,
             level.IsSequence() ? std::string("expected a non-empty list of tasks")
                                : "expected a level, a list of tasks (tasks is a list of levels: "
                                  "[[rcm], [pose]], not [rcm, pose])");
    }
    levels.emplace_back();
    for (std::size_t i = 0; i < level.size(); ++i) {
      levels.back().push_back(ReadTaskSpec(r, level[i], key + "[" + std::to_string(i) + "]"));
    }
  }
  return levels;
}

std::vector<TaskSpec> ReadConstraints(const Reader& r, const YAML::Node& node) {
  if (!node.IsSequence()) r.Fail(node, "constraints", "expected a list of constraints");
  std::vector<TaskSpec> constraints;
  for (std::size_t i = 0; i < node.size(); ++i) {
    constraints.push_back(ReadTaskSpec(r, node[i], "constraints[" + std::to_string(i) + "]"));
  }
  return constraints;
}

PathSpec ReadPath(const Reader& r, const YAML::Node& node) {
  r.CheckMap(node, "path",
             {"type", "center", "radius", "amplitudes", "points", "orientation", "file"});
  PathSpec path;
  const YAML::Node type_node = r.Require(node, "path", "type");
  const std::string type = r.String(type_node, "path.type");
  std::vector<const char*> required;
  if (type == "helix") {
    path.type = PathType::kHelix;
    required = {"center", "radius", "points", "orientation"};
  } else if (type == "lissajous") {
    path.type = PathType::kLissajous;
    required = {"center", "amplitudes", "points", "orientation"};
  } else if (type == "csv") {
    path.type = PathType::kCsv;
    required = {"file"};
  } else {
    r.Fail(type_node, "path.type",
           "unknown path type '" + type + "' (expected helix, lissajous or csv)");
  }
  // A key that the type does not use is a mistake, not something to ignore.
  for (const auto& entry : node) {
    const std::string& name = entry.first.Scalar();
    if (name == "type") continue;
    if (std::none_of(required.begin(), required.end(), [&](const char* k) { return name == k; })) {
      r.Fail(entry.first, "path." + name,
             "not used by path type '" + type + "'" +
                 (path.type == PathType::kCsv ? " (the CSV file gives every pose)" : ""));
    }
  }
  for (const char* key : required) r.Require(node, "path", key);

  if (path.type == PathType::kCsv) {
    path.file = r.File(node["file"], "path.file");
    return path;
  }
  path.center = r.Vector(node["center"], "path.center");
  path.points = r.Integer(node["points"], "path.points");
  path.orientation = r.Matrix(node["orientation"], "path.orientation");
  if (path.points < 2 || path.points > kMaxPathPoints) {
    r.Fail(node["points"], "path.points",
           "must be between 2 and " + std::to_string(kMaxPathPoints) + " (got " +
               std::to_string(path.points) + ")");
  }
  if (const std::string m = CheckRotation(path.orientation); !m.empty()) {
    r.Fail(node["orientation"], "path.orientation", m);
  }
  if (path.type == PathType::kHelix) {
    path.radius = r.Number(node["radius"], "path.radius");
    if (!(path.radius > 0.0)) {
      r.Fail(node["radius"], "path.radius", "must be > 0 (got " + FormatNumber(path.radius) + ")");
    }
  } else {
    path.amplitudes = r.Vector(node["amplitudes"], "path.amplitudes");
  }
  return path;
}

SolverSettings ReadSolver(const Reader& r, const YAML::Node& node) {
  SolverSettings s;  // defaults: rcmik/problems/settings.h
  if (node.IsNull()) return s;
  r.CheckMap(node, "solver",
             {"gains", "dt", "max_error", "rcm_error_max", "max_iterations", "max_time_ms",
              "manipulability", "max_step", "manipulability_steps", "objective_curvature"});
  if (const YAML::Node gains = node["gains"]; gains.IsDefined() && !gains.IsNull()) {
    std::vector<std::string> names;
    for (const GainField& f : kGainFields) names.emplace_back(f.name);
    r.CheckMap(gains, "solver.gains", names);
    for (const GainField& f : kGainFields) {
      if (const YAML::Node v = gains[f.name]; v.IsDefined()) {
        s.gains.*f.value = r.Number(v, std::string("solver.gains.") + f.name);
      }
    }
  }
  const struct {
    const char* name;
    double* value;
  } numbers[] = {{"dt", &s.dt},
                 {"max_error", &s.max_error},
                 {"rcm_error_max", &s.rcm_error_max},
                 {"max_time_ms", &s.max_time_ms},
                 {"max_step", &s.max_step}};
  for (const auto& f : numbers) {
    if (const YAML::Node v = node[f.name]; v.IsDefined()) {
      *f.value = r.Number(v, std::string("solver.") + f.name);
    }
  }
  if (const YAML::Node v = node["max_iterations"]; v.IsDefined()) {
    s.max_iterations = r.Integer(v, "solver.max_iterations");
  }
  if (const YAML::Node v = node["manipulability_steps"]; v.IsDefined()) {
    s.manipulability_steps = r.Integer(v, "solver.manipulability_steps");
  }
  if (const YAML::Node v = node["manipulability"]; v.IsDefined()) {
    s.manipulability = r.Bool(v, "solver.manipulability");
  }
  if (const YAML::Node v = node["objective_curvature"]; v.IsDefined()) {
    s.objective_curvature = r.Bool(v, "solver.objective_curvature");
  }
  return s;
}

// ---- Checks shared by LoadScenario and InstantiateScenario ----

Model LoadModel(const Scenario& scenario) {
  const std::string source = SourceName(scenario);
  std::error_code ec;
  if (!fs::is_regular_file(scenario.chain.urdf, ec)) {
    Fail(source, "chain.urdf", "cannot open URDF file '" + scenario.chain.urdf + "'");
  }
  try {
    return Model::FromUrdfFile(scenario.chain.urdf, scenario.chain.base, scenario.chain.tip);
  } catch (const InputError& e) {
    Fail(source, "chain", e.what());
  }
}

void CheckPathSpec(const Scenario& scenario) {
  const std::string source = SourceName(scenario);
  const PathSpec& path = scenario.path;
  if (path.type == PathType::kCsv) {
    if (path.file.empty()) Fail(source, "path.file", "no CSV file given");
    std::vector<Pose> poses;
    try {
      poses = CsvPath(path.file);
    } catch (const InputError& e) {
      Fail(source, "path.file", e.what());
    }
    if (poses.size() < 2) {
      Fail(source, "path.file",
           path.file + ": the CSV path has " + std::to_string(poses.size()) +
               " pose; a path needs at least 2");
    }
    return;
  }
  if (path.points < 2 || path.points > kMaxPathPoints) {
    Fail(source, "path.points",
         "must be between 2 and " + std::to_string(kMaxPathPoints) + " (got " +
             std::to_string(path.points) + ")");
  }
  if (!path.center.allFinite()) Fail(source, "path.center", "is not finite");
  if (const std::string m = CheckRotation(path.orientation); !m.empty()) {
    Fail(source, "path.orientation", m);
  }
  if (path.type == PathType::kHelix && !(path.radius > 0.0 && std::isfinite(path.radius))) {
    Fail(source, "path.radius",
         "must be a finite number > 0 (got " + FormatNumber(path.radius) + ")");
  }
  if (path.type == PathType::kLissajous && !path.amplitudes.allFinite()) {
    Fail(source, "path.amplitudes", "is not finite");
  }
}

// `start` and q0 agree: q0 is needed by `q0` and `first_point`, and not used
// (so not allowed) by `auto`.
void CheckStart(const Scenario& scenario) {
  const std::string source = SourceName(scenario);
  if (scenario.start == StartMode::kAuto) {
    if (scenario.q0.size() != 0) {
      Fail(source, "q0",
           "not used by start: auto (which finds a start from the joint-range midpoints); "
           "leave out q0, or leave out start to start from q0");
    }
    return;
  }
  if (scenario.q0.size() == 0) {
    Fail(source, "q0",
         std::string("missing required key (start: ") +
             (scenario.start == StartMode::kQ0 ? "q0" : "first_point") +
             " starts from q0; leave out start, or write start: auto, to let rcmik find a "
             "start configuration)");
  }
}

void CheckQ0(const Scenario& scenario, const Model& model) {
  CheckStart(scenario);
  if (scenario.start == StartMode::kAuto) return;
  const std::string source = SourceName(scenario);
  const VectorX& q0 = scenario.q0;
  if (q0.size() != model.num_joints()) {
    std::string names;
    for (const Joint& j : model.joints()) names += (names.empty() ? "" : ", ") + j.name;
    Fail(source, "q0",
         "expected " + std::to_string(model.num_joints()) + " values, one per joint of the chain " +
             scenario.chain.base + " -> " + scenario.chain.tip + " (" + names + "), got " +
             std::to_string(q0.size()));
  }
  for (int i = 0; i < model.num_joints(); ++i) {
    const Joint& joint = model.joints()[i];
    const std::string key = "q0[" + std::to_string(i) + "] (" + joint.name + ")";
    if (!std::isfinite(q0[i])) Fail(source, key, "is not finite");
    if (const std::string outside = OutsideJointLimits(q0[i], joint.lower, joint.upper);
        !outside.empty()) {
      Fail(source, key, outside);
    }
  }
}

std::optional<RcmGeometry> MakeRcm(const Scenario& scenario, const Model& model) {
  if (!scenario.rcm) return std::nullopt;
  const std::string source = SourceName(scenario);
  const RcmSpec& rcm = *scenario.rcm;
  const std::string chain = "'" + model.base_link() + "' -> '" + model.tip_link() + "'";
  const int pre = model.FindFrame(rcm.shaft_from);
  const int post = model.FindFrame(rcm.shaft_to);
  if (pre < 0) {
    Fail(source, "rcm.shaft_from", "link '" + rcm.shaft_from + "' is not on the chain " + chain);
  }
  if (post < 0) {
    Fail(source, "rcm.shaft_to", "link '" + rcm.shaft_to + "' is not on the chain " + chain);
  }
  if (post <= pre) {
    Fail(source, "rcm.shaft_to",
         "link '" + rcm.shaft_to + "' must come after rcm.shaft_from '" + rcm.shaft_from +
             "' on the chain " + chain);
  }
  if (!rcm.trocar.allFinite()) Fail(source, "rcm.trocar", "is not finite");
  std::optional<RcmGeometry> geometry;
  try {
    geometry = RcmGeometry::FromLinks(model, rcm.shaft_from, rcm.shaft_to, rcm.trocar);
  } catch (const InputError& e) {
    Fail(source, "rcm", e.what());
  }
  // Eqs. 15-17 need two distinct points on the shaft: links whose origins
  // coincide at q0 (e.g. joined by a fixed joint without offset) leave the
  // shaft line undefined from the first path point on. Without q0 (start:
  // auto) the check is made where the start search begins, unless a joint
  // between the shaft links can part them there (a prismatic joint at 0 of
  // a symmetric range): the search's restarts start elsewhere.
  const bool at_q0 = scenario.start != StartMode::kAuto;
  bool joint_between = false;
  for (const Joint& joint : model.joints()) {
    joint_between |= joint.frame > geometry->pre_frame && joint.frame <= geometry->post_frame;
  }
  double shaft_length = 0.0;
  if ((at_q0 || !joint_between) &&
      !ShaftDefinedAt(model, *geometry, at_q0 ? scenario.q0 : NominalConfiguration(model),
                      &shaft_length)) {
    Fail(source, "rcm",
         "the origins of shaft links '" + rcm.shaft_from + "' and '" + rcm.shaft_to +
             "' coincide at " + (at_q0 ? "q0" : "the joint-range midpoints") + " (" +
             FormatNumber(shaft_length) + " m apart): the shaft line is undefined");
  }
  return geometry;
}

// Why `retry_seeds` is refused ("" if it is not).
std::string RetrySeedsError(int retry_seeds) {
  if (retry_seeds >= 0 && retry_seeds <= kMaxRetrySeeds) return "";
  return "must be between 0 and " + std::to_string(kMaxRetrySeeds) + " (earlier points)";
}

void CheckSolver(const Scenario& scenario) {
  if (const std::string m = scenario.solver.Validate(); !m.empty()) {
    throw InputError(SourceName(scenario) + ": solver." + m);
  }
}

// YAML text as a node; a syntax error names `source`, line and column. A
// file holds one document: a second one (after "---") would not be read,
// so it is an error (an empty one, a trailing "---", is not).
YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  try {
    std::vector<YAML::Node> documents = YAML::LoadAll(text);
    for (std::size_t i = 1; i < documents.size(); ++i) {
      if (documents[i].IsNull()) continue;
      const YAML::Mark mark = documents[i].Mark();
      throw InputError(
          source + ": a second YAML document" +
          (mark.is_null() ? std::string() : " at line " + std::to_string(mark.line + 1)) +
          " (one document is read: this one would be ignored)");
    }
    return documents.empty() ? YAML::Node() : documents.front();
  } catch (const YAML::Exception& e) {
    std::string where;
    if (!e.mark.is_null()) {
      where = " at line " + std::to_string(e.mark.line + 1) + ", column " +
              std::to_string(e.mark.column + 1);
    }
    throw InputError(source + ": YAML syntax error" + where + ": " + e.msg);
  }
}

// Everything but the model: returns the validated model and RCM geometry.
struct Checked {
  Model model;
  std::optional<RcmGeometry> rcm;
};

// The stack of `tasks` and `constraints` (scenario.h ScenarioStack); its
// InputErrors name the entry (tasks[1][0], constraints[0]), not the source.
std::optional<Stack> BuildStackFromSpecs(const std::vector<std::vector<TaskSpec>>& tasks,
                                         const std::vector<TaskSpec>& constraints,
                                         const TaskBuildContext& context,
                                         const SolverSettings& settings, StackLayout layout) {
  if (tasks.empty() && constraints.empty()) {
    CheckPaperWeights(!context.shaft_from.empty(), settings);  // the solver's paper stack
    return std::nullopt;
  }
  if (!tasks.empty()) return BuildStack(tasks, constraints, context, settings);
  Stack stack = PaperStack(context.model, context.shaft_from, context.shaft_to, settings, layout);
  stack.constraints = BuildStack({}, constraints, context, settings).constraints;
  return stack;
}

std::optional<Stack> BuildScenarioStack(const Scenario& scenario, const Model& model,
                                        StackLayout layout) {
  const TaskBuildContext context{model, scenario.rcm ? scenario.rcm->shaft_from : "",
                                 scenario.rcm ? scenario.rcm->shaft_to : ""};
  try {
    return BuildStackFromSpecs(scenario.tasks, scenario.constraints, context, scenario.solver,
                               layout);
  } catch (const InputError& e) {
    throw InputError(SourceName(scenario) + ": " + e.what());
  }
}

Checked CheckScenario(const Scenario& scenario) {
  Model model = LoadModel(scenario);
  CheckQ0(scenario, model);
  std::optional<RcmGeometry> rcm = MakeRcm(scenario, model);
  CheckPathSpec(scenario);
  CheckSolver(scenario);
  if (const std::string m = RetrySeedsError(scenario.retry_seeds); !m.empty()) {
    Fail(SourceName(scenario), "retry_seeds", m);
  }
  BuildScenarioStack(scenario, model, StackLayout::kTwoLevel);  // names a bad task entry
  return Checked{std::move(model), rcm};
}

}  // namespace

Scenario LoadScenario(const std::string& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(file + ": scenario file not found");
  RequireReadableFile(file, "a scenario file");
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return ScenarioFromYaml(text.str(), file, fs::path(file).parent_path().string());
}

Scenario ScenarioFromYaml(const std::string& text, const std::string& file,
                          const std::string& base_dir) {
  const YAML::Node root = ParseYaml(text, file);
  if (!root.IsDefined() || root.IsNull()) {
    throw InputError(file + ": the file is empty (expected at least the keys chain and path)");
  }

  const Reader r(file, fs::path(base_dir));
  r.CheckMap(root, "",
             {"description", "chain", "rcm", "q0", "start", "seeding", "retry_seeds", "path",
              "solver", "tasks", "constraints"});

  Scenario scenario;
  scenario.file = file;
  scenario.name = fs::path(file).stem().string();
  if (const YAML::Node d = root["description"]; d.IsDefined()) {
    scenario.description = r.String(d, "description");
  }
  scenario.chain = ReadChain(r, r.Require(root, "", "chain"));
  if (const YAML::Node rcm = root["rcm"]; rcm.IsDefined() && !rcm.IsNull()) {
    scenario.rcm = ReadRcm(r, rcm);
  }
  const YAML::Node q0 = root["q0"];
  if (q0.IsDefined()) {
    scenario.q0 = r.Numbers(q0, "q0");
    if (scenario.q0.size() == 0) {
      r.Fail(q0, "q0",
             "expected one value per joint, got an empty list (leave out q0 to let "
             "rcmik find a start configuration)");
    }
  }
  scenario.start = q0.IsDefined() ? StartMode::kQ0 : StartMode::kAuto;
  if (const YAML::Node start = root["start"]; start.IsDefined()) {
    const std::string mode = r.String(start, "start");
    if (mode == "q0") {
      scenario.start = StartMode::kQ0;
    } else if (mode == "first_point") {
      scenario.start = StartMode::kFirstPoint;
    } else if (mode == "auto") {
      scenario.start = StartMode::kAuto;
    } else {
      r.Fail(start, "start", "unknown start '" + mode + "' (expected q0, first_point or auto)");
    }
  }  // q0 and start must agree: CheckStart, below
  if (const YAML::Node seeding = root["seeding"]; seeding.IsDefined()) {
    const std::string mode = r.String(seeding, "seeding");
    if (mode == "previous") {
      scenario.seeding = SeedingMode::kPrevious;
    } else if (mode == "common") {
      scenario.seeding = SeedingMode::kCommon;
    } else if (mode == "predicted") {
      scenario.seeding = SeedingMode::kPredicted;
    } else {
      r.Fail(seeding, "seeding",
             "unknown seeding '" + mode + "' (expected previous, common or predicted)");
    }
  }
  if (const YAML::Node retry = root["retry_seeds"]; retry.IsDefined()) {
    scenario.retry_seeds = r.Integer(retry, "retry_seeds");
    if (const std::string m = RetrySeedsError(scenario.retry_seeds); !m.empty()) {
      r.Fail(retry, "retry_seeds", m);  // with the line; CheckScenario has no node
    }
  }
  scenario.path = ReadPath(r, r.Require(root, "", "path"));
  if (const YAML::Node solver = root["solver"]; solver.IsDefined()) {
    scenario.solver = ReadSolver(r, solver);
  }
  if (const YAML::Node tasks = root["tasks"]; tasks.IsDefined() && !tasks.IsNull()) {
    scenario.tasks = ReadTasks(r, tasks);
  }
  if (const YAML::Node c = root["constraints"]; c.IsDefined() && !c.IsNull()) {
    scenario.constraints = ReadConstraints(r, c);
  }

  CheckScenario(scenario);  // URDF, q0, links, CSV contents, solver settings
  return scenario;
}

Vector3 RcmSpec::TrocarAt(int i) const {
  if (!motion) return trocar;
  return trocar +
         motion->amplitude * std::sin(2.0 * M_PI * static_cast<double>(i) / motion->period);
}

std::optional<Stack> ScenarioStack(const ScenarioInstance& instance, StackLayout layout) {
  return BuildScenarioStack(instance.scenario, instance.model, layout);
}

std::optional<Stack> StackFromYaml(const std::string& tasks, const std::string& constraints,
                                   const TaskBuildContext& context, const SolverSettings& settings,
                                   StackLayout layout, const std::string& tasks_source,
                                   const std::string& constraints_source) {
  // Each text is read by a Reader of its own source; the stack is built once
  // from both, and an entry's error names the source the entry came from.
  std::vector<std::vector<TaskSpec>> levels;
  std::vector<TaskSpec> specs;
  if (!tasks.empty()) {
    const YAML::Node node = ParseYaml(tasks, tasks_source);
    if (!node.IsNull()) levels = ReadTasks(Reader(tasks_source, fs::path()), node);
  }
  if (!constraints.empty()) {
    const YAML::Node node = ParseYaml(constraints, constraints_source);
    if (!node.IsNull()) specs = ReadConstraints(Reader(constraints_source, fs::path()), node);
  }
  try {
    return BuildStackFromSpecs(levels, specs, context, settings, layout);
  } catch (const InputError& e) {
    const std::string message = e.what();
    const bool constraint = message.rfind("constraints[", 0) == 0;
    throw InputError((constraint ? constraints_source : tasks_source) + ": " + message);
  }
}

ScenarioInstance InstantiateScenario(const Scenario& scenario, int points_override) {
  Checked checked = CheckScenario(scenario);
  if (points_override < 0 || points_override > kMaxPathPoints) {
    throw InputError(SourceName(scenario) + ": points override must be between 0 and " +
                     std::to_string(kMaxPathPoints) + " (got " + std::to_string(points_override) +
                     ")");
  }
  std::vector<Pose> path;
  try {
    path = MakePath(scenario.path, points_override);
  } catch (const InputError& e) {
    Fail(SourceName(scenario), "path", e.what());
  }
  // Finite keys can still make a pose or a trocar overflow (a center of
  // 1.7e308 plus a radius of 1e308; a motion period of 1e-320), which no
  // solver can be given.
  const PathSpec& spec = scenario.path;
  const char* keys = spec.type == PathType::kHelix       ? "path (center, radius)"
                     : spec.type == PathType::kLissajous ? "path (center, amplitudes)"
                                                         : "path";
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path[i].matrix().allFinite()) {
      Fail(SourceName(scenario), keys,
           "the pose of path point " + std::to_string(i) + " is not finite (overflow)");
    }
    if (scenario.rcm && !scenario.rcm->TrocarAt(static_cast<int>(i)).allFinite()) {
      Fail(SourceName(scenario), scenario.rcm->motion ? "rcm.motion" : "rcm.trocar",
           "the trocar at path point " + std::to_string(i) + " is not finite (overflow)");
    }
  }
  return ScenarioInstance{scenario, std::move(checked.model), checked.rcm, std::move(path)};
}

}  // namespace rcmik
