#include "suite/suite_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/number.h"

namespace rcmik::suite {
namespace fs = std::filesystem;

std::string ToString(Family family) {
  switch (family) {
    case Family::kRcmHelix:
      return "rcm_helix";
    case Family::kRcmLissajous:
      return "rcm_lissajous";
    case Family::kFreeLissajous:
      return "free_lissajous";
    case Family::kRcmRandomPoses:
      return "rcm_random_poses";
    case Family::kConflict:
      return "conflict";
  }
  return "unknown";
}

std::vector<Family> AllFamilies() {
  return {Family::kRcmHelix, Family::kRcmLissajous, Family::kFreeLissajous, Family::kRcmRandomPoses,
          Family::kConflict};
}

Family ParseFamily(const std::string& name, const std::string& where) {
  std::string list;
  for (Family family : AllFamilies()) {
    if (ToString(family) == name) return family;
    list += (list.empty() ? "" : ", ") + ToString(family);
  }
  throw InputError(where + ": unknown family '" + name + "' (expected " + list + ")");
}

namespace {

// Checks and reads suite-file nodes; every message names the file and key.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const {
    std::string line;
    if (node.IsDefined() && !node.Mark().is_null() && node.Mark().line >= 0) {
      line = " (line " + std::to_string(node.Mark().line + 1) + ")";
    }
    throw InputError(file_ + ": " + key + ": " + message + line);
  }

  void CheckMap(const YAML::Node& node, const std::string& key,
                const std::vector<std::string>& allowed) const {
    if (!node.IsMap()) Fail(node, key.empty() ? "(top level)" : key, "expected a mapping");
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : "?";
      const std::string full = key.empty() ? name : key + "." + name;
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(entry.first, full, "unknown key (expected one of: " + list + ")");
      }
      if (!seen.insert(name).second) Fail(entry.first, full, "duplicate key");
    }
  }

  YAML::Node Require(const YAML::Node& map, const std::string& key, const std::string& name) const {
    const YAML::Node node = map[name];
    if (!node.IsDefined() || node.IsNull()) {
      Fail(map, key.empty() ? name : key + "." + name, "missing required key");
    }
    return node;
  }

  std::string String(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || node.Scalar().empty()) Fail(node, key, "expected a non-empty string");
    return node.Scalar();
  }

  double Number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected a number");
    double value = 0.0;
    if (!ParseNumber(node.Scalar(), value) || !std::isfinite(value)) {
      Fail(node, key, "expected a finite number, got '" + node.Scalar() + "'");
    }
    return value;
  }

  long long Integer(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected an integer");
    long long value = 0;
    const IntegerText read = ParseInteger(node.Scalar(), value);
    if (read == IntegerText::kNotAnInteger) {
      Fail(node, key, "expected an integer, got '" + node.Scalar() + "'");
    }
    if (read == IntegerText::kOutOfRange) Fail(node, key, "integer out of range: " + node.Scalar());
    return value;
  }

  std::vector<std::string> Strings(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence()) Fail(node, key, "expected a list of names");
    std::vector<std::string> names;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item = key + "[" + std::to_string(i) + "]";
      names.push_back(String(node[i], item));
      if (!seen.insert(names.back()).second)
        Fail(node[i], item, "'" + names.back() + "' given twice");
    }
    if (names.empty()) Fail(node, key, "expected at least one name");
    return names;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

RobotSpec ReadRobot(const Reader& r, const YAML::Node& node, const std::string& key,
                    const fs::path& dir) {
  r.CheckMap(node, key, {"name", "urdf", "base", "tip", "shaft_from", "shaft_to", "start"});
  RobotSpec robot;
  robot.name = r.String(r.Require(node, key, "name"), key + ".name");
  for (char c : robot.name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
      r.Fail(node["name"], key + ".name",
             "'" + robot.name + "': use letters, digits and '_' only (it names directories)");
    }
  }
  fs::path urdf = r.String(r.Require(node, key, "urdf"), key + ".urdf");
  if (urdf.is_relative()) urdf = dir / urdf;
  robot.urdf = fs::absolute(urdf).lexically_normal().string();
  robot.base = r.String(r.Require(node, key, "base"), key + ".base");
  robot.tip = r.String(r.Require(node, key, "tip"), key + ".tip");
  robot.shaft_from = r.String(r.Require(node, key, "shaft_from"), key + ".shaft_from");
  robot.shaft_to = r.String(r.Require(node, key, "shaft_to"), key + ".shaft_to");
  const YAML::Node start = r.Require(node, key, "start");
  if (!start.IsSequence()) r.Fail(start, key + ".start", "expected a list of numbers");
  robot.start.resize(static_cast<Eigen::Index>(start.size()));
  for (std::size_t i = 0; i < start.size(); ++i) {
    robot.start[static_cast<Eigen::Index>(i)] =
        r.Number(start[i], key + ".start[" + std::to_string(i) + "]");
  }
  // The chain, the shaft links and the start, against the URDF.
  try {
    const Model model = Model::FromUrdfFile(robot.urdf, robot.base, robot.tip);
    model.CheckConfiguration(robot.start, "start");
    for (int i = 0; i < model.num_joints(); ++i) {
      const Joint& joint = model.joints()[static_cast<std::size_t>(i)];
      if (const std::string outside = OutsideJointLimits(robot.start[i], joint.lower, joint.upper);
          !outside.empty()) {
        throw InputError("start[" + std::to_string(i) + "] (" + joint.name + "): " + outside);
      }
    }
    const RcmGeometry rcm =
        RcmGeometry::FromLinks(model, robot.shaft_from, robot.shaft_to, Vector3::Zero());
    (void)rcm;
  } catch (const InputError& e) {
    r.Fail(node, key, std::string(e.what()));
  }
  return robot;
}

}  // namespace

SuiteSpec LoadSuiteFile(const std::string& file) {
  if (fs::is_directory(file)) throw InputError(file + ": is a directory, not a suite file");
  if (!fs::is_regular_file(file)) throw InputError(file + ": suite file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    std::string where;
    if (!e.mark.is_null()) where = " at line " + std::to_string(e.mark.line + 1);
    throw InputError(file + ": YAML syntax error" + where + ": " + e.msg);
  }
  const Reader r(file);
  if (!root.IsDefined() || root.IsNull()) {
    throw InputError(file + ": the file is empty (expected at least the key robots)");
  }
  r.CheckMap(root, "",
             {"description", "seed", "cases", "points", "solvers", "families", "solver", "robots"});
  SuiteSpec spec;
  spec.file = file;
  if (const YAML::Node d = root["description"]; d.IsDefined()) {
    spec.description = r.String(d, "description");
  }
  if (const YAML::Node seed = root["seed"]; seed.IsDefined()) {
    const long long value = r.Integer(seed, "seed");
    if (value < 0 || value > 4294967295LL) r.Fail(seed, "seed", "must be between 0 and 2^32 - 1");
    spec.seed = static_cast<std::uint32_t>(value);
  }
  if (const YAML::Node cases = root["cases"]; cases.IsDefined()) {
    const long long value = r.Integer(cases, "cases");
    if (value < 1 || value > kMaxSuiteCases) {
      r.Fail(cases, "cases", "must be between 1 and " + std::to_string(kMaxSuiteCases));
    }
    spec.cases = static_cast<int>(value);
  }
  if (const YAML::Node points = root["points"]; points.IsDefined()) {
    const long long value = r.Integer(points, "points");
    if (value < 2 || value > 100000) r.Fail(points, "points", "must be between 2 and 100000");
    spec.points = static_cast<int>(value);
  }
  if (const YAML::Node solvers = root["solvers"]; solvers.IsDefined()) {
    spec.solvers = r.Strings(solvers, "solvers");  // names checked against the registry by RunSuite
  }
  spec.families = AllFamilies();
  if (const YAML::Node families = root["families"]; families.IsDefined()) {
    spec.families.clear();
    const std::vector<std::string> names = r.Strings(families, "families");
    for (std::size_t i = 0; i < names.size(); ++i) {
      spec.families.push_back(
          ParseFamily(names[i], file + ": families[" + std::to_string(i) + "]"));
    }
  }
  if (const YAML::Node solver = root["solver"]; solver.IsDefined() && !solver.IsNull()) {
    r.CheckMap(solver, "solver",
               {"dt", "max_error", "rcm_error_max", "max_iterations", "max_time_ms", "max_step"});
    for (const auto& entry : solver) {
      const std::string name = entry.first.Scalar();
      const std::string key = "solver." + name;
      const double value = name == "max_iterations"
                               ? static_cast<double>(r.Integer(entry.second, key))
                               : r.Number(entry.second, key);
      if (!(value > 0.0) || (name == "max_iterations" && value > 2147483647.0)) {
        r.Fail(entry.second, key,
               "must be > 0" + std::string(name == "max_iterations" ? " (an integer)" : ""));
      }
      spec.solver.numbers.emplace_back(name, value);
    }
  }
  const YAML::Node robots = r.Require(root, "", "robots");
  if (!robots.IsSequence() || robots.size() == 0) {
    r.Fail(robots, "robots", "expected a non-empty list of robots");
  }
  std::set<std::string> names;
  const fs::path dir = fs::path(file).parent_path();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string key = "robots[" + std::to_string(i) + "]";
    spec.robots.push_back(ReadRobot(r, robots[i], key, dir));
    if (!names.insert(spec.robots.back().name).second) {
      r.Fail(robots[i]["name"], key + ".name",
             "robot '" + spec.robots.back().name + "' given twice");
    }
  }
  return spec;
}

}  // namespace rcmik::suite
