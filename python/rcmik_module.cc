// The compiled part of the `rcmik` Python package (python/rcmik/__init__.py
// re-exports it): chains, kinematics, scenarios, path tracking and a solver
// object, with numpy arrays in and out. Every value comes from the code the
// command line runs (cli/kinematics_command.h KinematicsJson,
// cli/track_command.h RunTrackScenario and SummaryJson); rcmik's InputError
// and UsageError become ValueError with the command line's message.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/compare_command.h"
#include "cli/exit_codes.h"
#include "cli/ik_command.h"
#include "cli/kinematics_command.h"
#include "cli/track_command.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/number.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/problems/settings.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/solver.h"
#include "rcmik/solvers/tracking.h"

namespace py = pybind11;

namespace rcmik::python {
namespace {

// A chain shared by the Python objects that use it (a Solver keeps its
// chain's model alive).
struct Chain {
  std::shared_ptr<const Model> model;
  std::string urdf, base, tip;
};

[[noreturn]] void Fail(const std::string& message) { throw py::value_error(message); }

// A JSON value as Python objects; with `arrays`, a list of numbers becomes
// a 1-D numpy array and a list of equally long lists of numbers a 2-D one.
py::object ToPython(const nlohmann::ordered_json& j, bool arrays) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = ToPython(value, arrays);
      return d;
    }
    case nlohmann::json::value_t::array: {
      const auto numbers = [](const nlohmann::ordered_json& a) {
        return a.is_array() && !a.empty() &&
               std::all_of(a.begin(), a.end(), [](const auto& v) { return v.is_number(); });
      };
      if (arrays && numbers(j)) {
        py::array_t<double> out(static_cast<py::ssize_t>(j.size()));
        auto view = out.mutable_unchecked<1>();
        for (std::size_t i = 0; i < j.size(); ++i) {
          view(static_cast<py::ssize_t>(i)) = j[i].get<double>();
        }
        return std::move(out);
      }
      if (arrays && !j.empty() && std::all_of(j.begin(), j.end(), [&](const auto& row) {
            return numbers(row) && row.size() == j.front().size();
          })) {
        const auto rows = static_cast<py::ssize_t>(j.size());
        const auto cols = static_cast<py::ssize_t>(j.front().size());
        py::array_t<double> out({rows, cols});
        auto view = out.mutable_unchecked<2>();
        for (py::ssize_t r = 0; r < rows; ++r) {
          for (py::ssize_t c = 0; c < cols; ++c) {
            view(r, c) = j[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>();
          }
        }
        return std::move(out);
      }
      py::list list;
      for (const auto& value : j) list.append(ToPython(value, arrays));
      return std::move(list);
    }
    default:
      return py::none();
  }
}

// A Python or numpy bool (numpy's has __index__, and is no Python bool).
bool IsBool(const py::handle& value) {
  return py::isinstance<py::bool_>(value) ||
         py::cast<std::string>(py::type::of(value).attr("__name__")) == "bool_";
}

// A str or bytes, or an array or (nested) sequence holding one.
bool HoldsText(const py::handle& values) {
  if (py::isinstance<py::str>(values) || py::isinstance<py::bytes>(values)) return true;
  if (py::isinstance<py::array>(values)) {
    const py::array array = py::reinterpret_borrow<py::array>(values);
    const char kind = array.dtype().kind();
    if (kind == 'U' || kind == 'S') return true;
    if (kind != 'O') return false;
    for (const py::handle item : array.attr("flat")) {
      if (HoldsText(item)) return true;
    }
    return false;
  }
  if (py::isinstance<py::sequence>(values)) {
    for (const py::handle item : py::reinterpret_borrow<py::sequence>(values)) {
      if (HoldsText(item)) return true;
    }
  }
  return false;
}

// values as a float64 array, or a ValueError naming the argument: numpy's
// conversion fails on a non-number (ensure() then returns null with a
// Python error set), and a complex value would lose its imaginary part.
py::array_t<double> Doubles(const py::handle& values, const std::string& name,
                            const char* expected) {
  if (py::isinstance<py::array>(values) &&
      py::reinterpret_borrow<py::array>(values).dtype().kind() == 'c') {
    Fail(name + ": expected " + expected + ", got complex values");
  }
  // A bool is no number here (numpy would read True as 1.0).
  if (py::isinstance<py::array>(values)
          ? py::reinterpret_borrow<py::array>(values).dtype().kind() == 'b'
          : IsBool(values)) {
    Fail(name + ": expected " + expected + ", got booleans");
  }
  if (py::isinstance<py::sequence>(values) && !py::isinstance<py::str>(values)) {
    for (const py::handle item : py::reinterpret_borrow<py::sequence>(values)) {
      if (IsBool(item)) Fail(name + ": expected " + expected + ", got booleans");
    }
  }
  // Nor is text (numpy parses '0.5' as 0.5; the scenario files refuse a
  // quoted number, a helper's sweep found strings solved here).
  if (HoldsText(values)) Fail(name + ": expected " + expected + ", got strings");
  auto array = py::array_t<double, py::array::forcecast>::ensure(values);
  if (!array) {
    PyErr_Clear();
    Fail(name + ": expected " + expected);
  }
  return array;
}

VectorX Values(const py::handle& values, const std::string& name, Eigen::Index expected) {
  VectorX v;
  try {
    v = py::cast<VectorX>(Doubles(values, name, "a sequence of numbers"));
  } catch (const py::cast_error&) {
    Fail(name + ": expected a sequence of numbers");
  }
  if (v.size() != expected) {
    Fail(name + ": expected " + std::to_string(expected) + " values, got " +
         std::to_string(v.size()));
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) Fail(name + "[" + std::to_string(i) + "]: non-finite value");
  }
  return v;
}

Vector3 Point(const py::handle& values, const std::string& name) { return Values(values, name, 3); }

// An integer that fits an int, or a ValueError naming it: a Python int or
// any integer type with __index__ (numpy's), not a bool.
int Integer(const py::handle& value, const std::string& name) {
  if (IsBool(value) || PyFloat_Check(value.ptr()) || !PyIndex_Check(value.ptr())) {
    Fail(name + ": expected an integer, got " + std::string(py::repr(value)));
  }
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) {
    PyErr_Clear();
    Fail(name + ": expected an integer, got " + std::string(py::repr(value)));
  }
  const long long v = PyLong_AsLongLong(index.ptr());
  if ((v == -1 && PyErr_Occurred() != nullptr) || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max()) {
    PyErr_Clear();
    Fail(name + ": integer out of range, got " + std::string(py::repr(value)));
  }
  return static_cast<int>(v);
}

Chain LoadChain(const std::string& urdf, const std::string& base, const std::string& tip) {
  return Chain{std::make_shared<const Model>(Model::FromUrdfFile(urdf, base, tip)), urdf, base,
               tip};
}

py::dict Kinematics(const Chain& chain, const py::handle& q_values, const py::object& trocar,
                    const py::object& shaft) {
  const VectorX q = Values(q_values, "q", chain.model->num_joints());
  std::optional<cli::KinematicsRcm> rcm;
  if (!trocar.is_none()) {
    if (shaft.is_none()) Fail("trocar needs shaft=(shaft_from, shaft_to)");
    std::pair<std::string, std::string> links;
    try {
      links = py::cast<std::pair<std::string, std::string>>(shaft);
    } catch (const py::cast_error&) {
      Fail("shaft: expected (shaft_from, shaft_to), two link names, got " +
           std::string(py::repr(shaft)));
    }
    rcm = cli::KinematicsRcm{Point(trocar, "trocar"), links.first, links.second};
  } else if (!shaft.is_none()) {
    Fail("shaft needs trocar");
  }
  return ToPython(cli::KinematicsJson(*chain.model, q, rcm), true);
}

std::vector<std::pair<std::string, std::string>> Solvers() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& name : SolverNames()) out.emplace_back(name, SolverDescription(name));
  return out;
}

struct TrackOutput {
  py::dict summary;
  py::dict points;
};

py::dict PointsDict(const TrackResult& result) {
  const auto count = static_cast<py::ssize_t>(result.points.size());
  const py::ssize_t n =
      result.points.empty() ? 0 : static_cast<py::ssize_t>(result.points.front().q.size());
  py::array_t<std::int64_t> index(count), iterations(count);
  py::array_t<double> solve_us(count), manipulability(count), rcm_error(count), pose_error(count),
      clearance(count), trocar_x(count), trocar_y(count), trocar_z(count), q({count, n});
  py::array_t<bool> violation(count);
  py::list status;
  for (py::ssize_t i = 0; i < count; ++i) {
    const PointRecord& p = result.points[static_cast<std::size_t>(i)];
    index.mutable_at(i) = p.index;
    status.append(std::string(ToString(p.status)));
    iterations.mutable_at(i) = p.iterations;
    solve_us.mutable_at(i) = p.solve_us;
    manipulability.mutable_at(i) = p.manipulability;
    rcm_error.mutable_at(i) = p.rcm_error_m;
    pose_error.mutable_at(i) = p.pose_error;
    violation.mutable_at(i) = p.limit_violation;
    // points.csv leaves the column empty without distance tasks: NaN here.
    clearance.mutable_at(i) = std::isfinite(p.min_clearance_m) ? p.min_clearance_m : std::nan("");
    trocar_x.mutable_at(i) = p.trocar.x();
    trocar_y.mutable_at(i) = p.trocar.y();
    trocar_z.mutable_at(i) = p.trocar.z();
    for (py::ssize_t k = 0; k < n; ++k) q.mutable_at(i, k) = p.q[k];
  }
  py::dict d;
  d["index"] = index;
  d["status"] = py::array(status);
  d["iterations"] = iterations;
  d["solve_us"] = solve_us;
  d["manipulability"] = manipulability;
  d["rcm_error_m"] = rcm_error;
  d["pose_error"] = pose_error;
  d["limit_violation"] = violation;
  d["min_clearance_m"] = clearance;
  if (result.moving_trocar) {  // as in points.csv: only a moving trocar
    d["trocar_x"] = trocar_x;
    d["trocar_y"] = trocar_y;
    d["trocar_z"] = trocar_z;
  }
  d["q"] = q;
  return d;
}

TrackOutput Track(const Scenario& scenario, const std::string& solver,
                  const py::object& manipulability_value, const py::object& points_value) {
  std::optional<bool> manipulability;
  if (!manipulability_value.is_none()) {
    if (!IsBool(manipulability_value)) {
      Fail("manipulability: expected None, True or False, got " +
           std::string(py::repr(manipulability_value)));
    }
    manipulability = PyObject_IsTrue(manipulability_value.ptr()) == 1;
  }
  std::optional<int> points;
  if (!points_value.is_none()) points = Integer(points_value, "points");
  if (points && (*points < 1 || *points > kMaxPathPoints)) {
    Fail("points: must be between 1 and " + std::to_string(kMaxPathPoints) + " (got " +
         std::to_string(*points) + ")");
  }
  cli::CheckSolverList({solver}, "solver");  // named as the argument, not as track's --solver
  TrackResult result;
  nlohmann::ordered_json summary;
  {
    py::gil_scoped_release release;
    const ScenarioInstance instance = InstantiateScenario(scenario, points.value_or(0));
    result = cli::RunTrackScenario(instance, solver, manipulability, "");
    summary = cli::SummaryJson(result);
  }
  return TrackOutput{py::cast<py::dict>(ToPython(summary, false)), PointsDict(result)};
}

// A dict key that must be a string, or a ValueError naming the dict.
std::string Key(const py::handle& key, const std::string& dict) {
  if (!py::isinstance<py::str>(key)) {
    Fail(dict + ": keys must be strings, got " + std::string(py::repr(key)));
  }
  return py::cast<std::string>(key);
}

// The scenario file's `solver:` keys (docs/scenarios.md) as a dict.
SolverSettings SettingsFromDict(const py::dict& d) {
  SolverSettings s;
  const auto number = [](const py::handle& v, const std::string& key) {
    // A Python float or int, or numpy's (np.float64 is a float, np.int64 has
    // __index__, np.float32 and np.float16 are numpy.floating).
    const bool numpy_float = py::isinstance(v, py::module_::import("numpy").attr("floating"));
    if (IsBool(v) || !(PyFloat_Check(v.ptr()) || PyIndex_Check(v.ptr()) || numpy_float)) {
      Fail("settings." + key + ": expected a number, got " + std::string(py::repr(v)) + " (" +
           std::string(py::str(py::type::of(v).attr("__name__"))) + ")");
    }
    if (PyFloat_Check(v.ptr()) || numpy_float) {
      return py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(v)));
    }
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
    const double value = index ? PyLong_AsDouble(index.ptr()) : 0.0;
    if (!index || PyErr_Occurred() != nullptr) {
      PyErr_Clear();
      Fail("settings." + key + ": number out of range, got " + std::string(py::repr(v)));
    }
    return value;
  };
  const auto integer = [](const py::handle& v, const std::string& key) {
    return Integer(v, "settings." + key);
  };
  for (const auto& [key_handle, value] : d) {
    const std::string key = Key(key_handle, "settings");
    if (key == "gains") {
      if (!py::isinstance<py::dict>(value)) {
        Fail("settings.gains: expected a dict of gains, got " + std::string(py::repr(value)));
      }
      for (const auto& [gain_handle, gain] : py::cast<py::dict>(value)) {
        const std::string name = Key(gain_handle, "settings.gains");
        // The scenario file's solver.gains names (rcmik/problems/settings.h).
        const std::pair<const char*, double TaskGains::*> fields[] = {
            {"K_t1", &TaskGains::K_t1}, {"K_t2", &TaskGains::K_t2}, {"K_t3", &TaskGains::K_t3},
            {"K_r1", &TaskGains::K_r1}, {"K_r2", &TaskGains::K_r2}, {"K_r3", &TaskGains::K_r3},
            {"K_d1", &TaskGains::K_d1}, {"K_d2", &TaskGains::K_d2}, {"K_w1", &TaskGains::K_w1},
            {"K_w2", &TaskGains::K_w2}};
        bool known = false;
        for (const auto& [field, member] : fields) {
          if (name == field) {
            s.gains.*member = number(gain, "gains." + name);
            known = true;
          }
        }
        if (!known) Fail("settings.gains." + name + ": unknown gain");
      }
    } else if (key == "dt") {
      s.dt = number(value, key);
    } else if (key == "max_error") {
      s.max_error = number(value, key);
    } else if (key == "rcm_error_max") {
      s.rcm_error_max = number(value, key);
    } else if (key == "max_iterations") {
      s.max_iterations = integer(value, key);
    } else if (key == "max_time_ms") {
      s.max_time_ms = number(value, key);
    } else if (key == "manipulability" || key == "objective_curvature") {
      if (!IsBool(value)) {
        Fail("settings." + key + ": expected a bool, got " + std::string(py::repr(value)));
      }
      (key == "manipulability" ? s.manipulability : s.objective_curvature) =
          PyObject_IsTrue(value.ptr()) == 1;
    } else if (key == "max_step") {
      s.max_step = number(value, key);
    } else if (key == "manipulability_steps") {
      s.manipulability_steps = integer(value, key);
    } else {
      Fail("settings." + key +
           ": unknown key (expected one of: gains, dt, max_error, rcm_error_max, "
           "max_iterations, max_time_ms, manipulability, max_step, manipulability_steps, "
           "objective_curvature)");
    }
  }
  // Before the stack is built from them (a K_t1 of -1 had been refused as
  // "0 would leave the RCM task out", by the stack; a helper's sweep).
  if (const std::string message = s.Validate(); !message.empty()) Fail("settings." + message);
  return s;
}

py::array_t<double> Array(const VectorX& v) { return py::array_t<double>(v.size(), v.data()); }

// A solver set up once for a chain, for control loops.
// Cls.__new__(Cls) without __init__ makes an object whose C++ value pybind11
// has allocated but not constructed; reading it had crashed (a helper's
// sweep). A class built only in C++ refuses __new__ (RefuseNew); for one
// with __init__, each method takes its value through Constructed.
void RefuseNew(py::object cls, const std::string& name, const std::string& how) {
  cls.attr("__new__") =
      py::staticmethod(py::cpp_function([name, how](const py::args&) -> py::object {
        throw py::type_error("rcmik." + name + " cannot be created directly: " + how);
      }));
}
template <typename T>
T& Constructed(py::handle self, const char* name) {
  auto* instance = reinterpret_cast<py::detail::instance*>(self.ptr());
  const py::detail::value_and_holder held = instance->get_value_and_holder();
  if (!held.holder_constructed()) {
    throw py::type_error(std::string("rcmik.") + name +
                         ": __init__ was never called on this object");
  }
  return *held.value_ptr<T>();
}

class PySolver {
 public:
  // tasks, constraints: YAML text of a scenario file's keys of those names
  // ("" = none; rcmik.Solver writes lists as YAML).
  PySolver(const std::string& name, const Chain& chain, const py::object& rcm,
           const py::object& settings, const std::string& tasks, const std::string& constraints)
      : model_(chain.model) {
    try {
      solver_ = CreateSolver(name);
    } catch (const InputError& e) {
      Fail(std::string("solver: ") + e.what());
    }
    std::optional<RcmGeometry> geometry;
    std::string shaft_from, shaft_to;
    if (!rcm.is_none()) {
      if (!py::isinstance<py::dict>(rcm)) {
        Fail("rcm: expected None or a dict {trocar, shaft_from, shaft_to}, got " +
             std::string(py::repr(rcm)));
      }
      const py::dict r = py::cast<py::dict>(rcm);
      for (const auto& [key, value] : r) {
        const std::string k = Key(key, "rcm");
        if (k != "trocar" && k != "shaft_from" && k != "shaft_to") {
          Fail("rcm." + k + ": unknown key (expected one of: trocar, shaft_from, shaft_to)");
        }
      }
      for (const char* k : {"trocar", "shaft_from", "shaft_to"}) {
        if (!r.contains(k)) Fail(std::string("rcm: missing key ") + k);
      }
      for (const char* k : {"shaft_from", "shaft_to"}) {
        if (!py::isinstance<py::str>(r[k])) {
          Fail(std::string("rcm.") + k + ": expected a link name, got " +
               std::string(py::repr(r[k])));
        }
      }
      shaft_from = py::cast<std::string>(r["shaft_from"]);
      shaft_to = py::cast<std::string>(r["shaft_to"]);
      geometry =
          RcmGeometry::FromLinks(*model_, shaft_from, shaft_to, Point(r["trocar"], "rcm.trocar"));
    }
    if (!settings.is_none() && !py::isinstance<py::dict>(settings)) {
      Fail("settings: expected None or a dict of solver settings, got " +
           std::string(py::repr(settings)));
    }
    const SolverSettings s =
        settings.is_none() ? SolverSettings{} : SettingsFromDict(py::cast<py::dict>(settings));
    // As `rcmik ik --tasks / --constraints` reads them.
    const std::optional<Stack> stack =
        StackFromYaml(tasks, constraints, {*model_, shaft_from, shaft_to}, s,
                      solver_->default_layout(), "Solver tasks", "Solver constraints");
    solver_->Setup(*model_, geometry, s, stack);
    geometry_ = geometry;
  }

  std::string name() const { return std::string(solver_->name()); }

  void SetTrocar(const py::handle& trocar) {
    if (!geometry_) Fail("set_trocar: the solver was made without an rcm");
    const Vector3 p = Point(trocar, "trocar");
    const std::lock_guard<std::mutex> lock(mutex_);
    solver_->SetTrocar(p);
  }

  // `carry`: start phase 2 from the state the last solve that met the
  // tolerances left (IkSolver::Solve's `start`), as TrackPath passes it along
  // a path; else afresh.
  py::dict Solve(const py::handle& position, const py::handle& rotation, const py::handle& seed,
                 bool carry) {
    Pose X_BEd = Pose::Identity();
    X_BEd.translation() = Point(position, "target_position");
    Matrix3 R;
    try {
      R = py::cast<Matrix3>(Doubles(rotation, "target_rotation", "a 3 x 3 matrix"));
    } catch (const py::cast_error&) {
      Fail("target_rotation: expected a 3 x 3 matrix");
    }
    if (!IsRotation(R)) Fail("target_rotation: not a rotation matrix (tolerance 1e-6)");
    X_BEd.linear() = R;
    const VectorX q0 = Values(seed, "seed", model_->num_joints());
    // As `rcmik ik` checks a seeds file (the library itself clamps a seed).
    for (int j = 0; j < model_->num_joints(); ++j) {
      const Joint& joint = model_->joints()[static_cast<std::size_t>(j)];
      if (const std::string outside = OutsideJointLimits(q0[j], joint.lower, joint.upper);
          !outside.empty()) {
        Fail("seed[" + std::to_string(j) + "] (joint " + joint.name + "): " + outside);
      }
    }
    if (const std::string undefined = cli::UndefinedShaftAt(*model_, geometry_, q0);
        !undefined.empty()) {
      Fail("seed: " + undefined);
    }
    SolveResult r;
    {
      // One solve at a time per solver (its state); the GIL is released
      // first, so a thread waiting here does not hold it.
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);
      solver_->Solve(X_BEd, q0, r, carry && has_carried_ ? &carried_ : nullptr);
      if (MetTolerances(r.status)) {
        carried_ = r.optimisation;
        has_carried_ = true;
      }
    }
    py::dict d;
    d["q"] = Array(r.q);
    d["status"] = std::string(ToString(r.status));
    d["iterations"] = r.iterations;
    d["pose_error"] = r.pose_error;
    d["rcm_error"] = r.rcm_error;
    d["manipulability"] = r.manipulability;
    d["shaft_fraction"] = cli::ShaftFractionAt(*model_, geometry_, r.q);  // as ik's column
    d["min_clearance"] = r.min_clearance;  // +inf without a distance task or constraint
    d["solve_time_us"] = r.solve_time_us;
    d["limit_clamps"] = r.limit_clamps;
    d["limit_violation"] = r.limit_violation;
    d["clock_cut"] = r.clock_cut;
    d["message"] = std::string(r.message);
    return d;
  }

 private:
  std::shared_ptr<const Model> model_;
  std::unique_ptr<IkSolver> solver_;
  std::optional<RcmGeometry> geometry_;  // its shaft frames: the seed check
  std::mutex mutex_;                     // Solve and SetTrocar, from any thread
  OptimisationState carried_;            // of the last solve that met the tolerances
  bool has_carried_ = false;
};

}  // namespace
}  // namespace rcmik::python

PYBIND11_MODULE(_rcmik, m) {
  using namespace rcmik;
  using namespace rcmik::python;
  m.doc() = "rcmik: constrained inverse kinematics of surgical robots (compiled part)";
  // pybind11 (2.10) looks numpy's C API up on first use, in a function-local
  // static that imports numpy: two threads reaching it first together
  // deadlock (one waits on the static with the GIL, the other imports
  // without it). One array made here, at import, initialises it.
  { const py::array_t<double> numpy_api_initialised(0); }

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const cli::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Chain>(m, "Chain", "A kinematic chain from a URDF (load_chain)")
      .def_property_readonly("joint_names", [](const Chain& c) { return c.model->joint_names(); })
      .def_property_readonly("lower", [](const Chain& c) { return Array(c.model->lower_limits()); })
      .def_property_readonly("upper", [](const Chain& c) { return Array(c.model->upper_limits()); })
      .def_property_readonly("n", [](const Chain& c) { return c.model->num_joints(); })
      .def_readonly("urdf", &Chain::urdf)
      .def_readonly("base", &Chain::base)
      .def_readonly("tip", &Chain::tip)
      .def("__repr__", [](const Chain& c) {
        return "<rcmik.Chain " + c.base + " -> " + c.tip + ", " +
               std::to_string(c.model->num_joints()) + " joints, " + c.urdf + ">";
      });

  RefuseNew(m.attr("Chain"), "Chain", "use rcmik.load_chain");

  m.def("load_chain", &LoadChain, py::arg("urdf"), py::arg("base"), py::arg("tip"),
        "The chain from link `base` to link `tip` of a URDF file.");
  m.def("kinematics", &Kinematics, py::arg("chain"), py::arg("q"), py::arg("trocar") = py::none(),
        py::arg("shaft") = py::none(),
        "The `rcmik kinematics` report at q as a dict of numpy arrays; with trocar (x, y, z) and "
        "shaft (shaft_from, shaft_to), also `rcm`.");
  m.def("solvers", &Solvers, "The registered solvers: a list of (name, description).");

  py::class_<Scenario>(m, "Scenario", "A scenario (load_scenario, scenario_from_dict)")
      .def_readonly("name", &Scenario::name)
      .def_readonly("file", &Scenario::file)
      .def_readonly("description", &Scenario::description)
      .def_property_readonly("urdf", [](const Scenario& s) { return s.chain.urdf; })
      .def_property_readonly("base", [](const Scenario& s) { return s.chain.base; })
      .def_property_readonly("tip", [](const Scenario& s) { return s.chain.tip; })
      .def("__repr__",
           [](const Scenario& s) { return "<rcmik.Scenario " + s.name + " (" + s.file + ")>"; });
  RefuseNew(m.attr("Scenario"), "Scenario", "use rcmik.load_scenario or rcmik.scenario_from_dict");
  m.def("load_scenario", &LoadScenario, py::arg("path"), "A scenario file (docs/scenarios.md).");
  m.def("_scenario_from_yaml", &ScenarioFromYaml, py::arg("text"), py::arg("name"),
        py::arg("base_dir"));

  py::class_<TrackOutput>(m, "TrackResult", "What track() returns: .summary and .points")
      .def_readonly("summary", &TrackOutput::summary)
      .def_readonly("points", &TrackOutput::points);
  RefuseNew(m.attr("TrackResult"), "TrackResult", "use rcmik.track");
  m.def("_track", &Track, py::arg("scenario"), py::arg("solver"),
        py::arg("manipulability") = py::none(), py::arg("points") = py::none());

  py::class_<PySolver>(m, "_Solver", "One solver set up for a chain (rcmik.Solver)")
      .def(py::init<const std::string&, const Chain&, const py::object&, const py::object&,
                    const std::string&, const std::string&>(),
           py::arg("name"), py::arg("chain"), py::arg("rcm") = py::none(),
           py::arg("settings") = py::none(), py::arg("tasks") = "", py::arg("constraints") = "")
      .def_property_readonly(
          "name", [](py::handle self) { return Constructed<PySolver>(self, "Solver").name(); })
      .def(
          "set_trocar",
          [](py::handle self, const py::handle& trocar) {
            Constructed<PySolver>(self, "Solver").SetTrocar(trocar);
          },
          py::arg("trocar"),
          "Moves the trocar of the following solves to `trocar` ([x, y, z], m, base frame); "
          "a solver without an rcm refuses it.")
      .def(
          "solve",
          [](py::handle self, const py::handle& position, const py::handle& rotation,
             const py::handle& seed, const py::handle& carry) {
            if (!IsBool(carry)) {
              Fail("carry: expected True or False, got " + std::string(py::repr(carry)));
            }
            return Constructed<PySolver>(self, "Solver")
                .Solve(position, rotation, seed, PyObject_IsTrue(carry.ptr()) == 1);
          },
          py::arg("target_position"), py::arg("target_rotation"), py::arg("seed"),
          py::arg("carry") = false,
          "Solves one target pose from `seed` (n joint values, chain order): target_position "
          "[3] (m, base frame), target_rotation 3 x 3 (rows). Returns a dict: q, status, "
          "iterations, pose_error, rcm_error (m), manipulability, shaft_fraction (NaN without "
          "an rcm), min_clearance (m, the smallest over the distance tasks and constraints, "
          "negative inside one; inf without any), solve_time_us, limit_clamps, "
          "limit_violation, clock_cut (the clock decided "
          "a stage: SolveResult::clock_cut), message. A failure is a status, never an "
          "exception. carry=True starts the optimisation phase from the state (trust region, "
          "curvature model) the last solve that met the tolerances left, as `track` carries it "
          "from point to point of a path; by default each solve starts it afresh.");
}
