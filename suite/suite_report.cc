#include "suite/suite_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>

#include "rcmik/solvers/tracking.h"

namespace rcmik::suite {
using Json = nlohmann::ordered_json;

namespace {

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

std::string Percent(long long part, long long whole) {
  return whole > 0 ? Format("%.1f", 100.0 * static_cast<double>(part) / static_cast<double>(whole))
                   : std::string("-");
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  return SummariseTimes(std::move(v)).median;
}

struct Cell {  // one (family, solver, off/on)
  long long points = 0, converged = 0, fallback = 0;
  int cases = 0, fully = 0;
  double m_sum = 0.0;
  std::vector<double> times;
  std::vector<double> max_rcm, max_pose;  // per case
  std::map<std::string, long long> statuses;
};

using Key = std::tuple<std::string, std::string, bool>;  // family, solver, manipulability

}  // namespace

void WriteSuiteMarkdown(const SuiteReport& report, std::ostream& out) {
  const Json& doc = *report.document;
  const Json& suite = doc["suite"];
  const Json& run = doc["run"];
  const Json& machine = doc["machine"];
  std::vector<std::string> families, solvers;
  for (const Json& f : suite["families"]) families.push_back(f.get<std::string>());
  for (const Json& s : suite["solvers"]) solvers.push_back(s.get<std::string>());

  std::map<Key, Cell> cells;
  std::map<Key, Cell> conflict_variant;  // key family = variant
  // m change: per (family, solver) the relative change over cases fully tracked off and on.
  std::map<std::pair<std::string, std::string>, std::vector<double>> m_change;
  std::vector<std::string> status_names;
  for (const Json& c : *report.cases_with_times) {
    const std::string family = c["family"].get<std::string>();
    std::map<std::string, std::pair<double, double>>
        m_off_on;  // solver -> (off, on), -1 = not fully
    for (const Json& r : c["runs"]) {
      const std::string solver = r["solver"].get<std::string>();
      const bool on = r["manipulability"].get<bool>();
      Cell& cell = cells[{family, solver, on}];
      const int points = r["points"].get<int>(), converged = r["converged"].get<int>();
      cell.points += points;
      cell.converged += converged;
      cell.fallback += r["fallback"].get<int>();
      cell.cases += 1;
      cell.fully += converged == points ? 1 : 0;
      cell.m_sum += r["avg_manipulability"].get<double>();
      for (const Json& t : r["times_us"]) cell.times.push_back(t.get<double>());
      cell.max_rcm.push_back(r["max_rcm_error_m"].get<double>());
      cell.max_pose.push_back(r["max_pose_error"].get<double>());
      for (const auto& [name, count] : r["statuses"].items()) {
        cell.statuses[name] += count.get<long long>();
        if (std::find(status_names.begin(), status_names.end(), name) == status_names.end()) {
          status_names.push_back(name);
        }
      }
      if (c.contains("variant")) {
        Cell& v = conflict_variant[{c["variant"].get<std::string>(), solver, on}];
        v.cases += 1;
        v.points += points;
        v.converged += converged;
        v.max_rcm.push_back(r["max_rcm_error_m"].get<double>());
        v.max_pose.push_back(r["max_pose_error"].get<double>());
      }
      auto& pair = m_off_on.try_emplace(solver, -1.0, -1.0).first->second;
      (on ? pair.second : pair.first) =
          converged == points ? r["avg_manipulability"].get<double>() : -1.0;
    }
    for (const auto& [solver, pair] : m_off_on) {
      if (pair.first > 0.0 && pair.second >= 0.0) {
        m_change[{family, solver}].push_back((pair.second - pair.first) / pair.first);
      }
    }
  }

  const int ranks = run["ranks"].get<int>(), jobs = run["jobs_per_rank"].get<int>();
  out << "# rcmik suite\n\n";
  if (!suite["description"].get<std::string>().empty()) {
    out << suite["description"].get<std::string>() << "\n\n";
  }
  out << "- Command: `" << run["command"].get<std::string>() << "`\n";
  out << "- Suite file: `" << suite["file"].get<std::string>() << "`, seed "
      << suite["seed"].get<long long>() << "; " << suite["cases"].get<int>() << " cases ("
      << suite["robots"].size() << " robots x " << families.size() << " families x "
      << suite["cases_per_robot_and_family"].get<int>() << "), " << suite["points"].get<int>()
      << " points per case; " << solvers.size()
      << " solvers, manipulability optimisation off and on.\n";
  std::string robots;
  for (const Json& r : suite["robots"])
    robots += (robots.empty() ? "" : ", ") + r.get<std::string>();
  out << "- Robots: " << robots << ".\n";
  out << "- Wall time: " << Format("%.1f", run["wall_time_s"].get<double>()) << " s with " << ranks
      << " rank(s) x " << jobs << " job(s): up to " << ranks * jobs
      << " cases ran beside each other on a machine with " << machine.value("cores", 0)
      << " cores, so every solve time below was measured with that many solves running at once.\n";
  out << "- Machine: " << machine.value("cpu", std::string("?")) << ", "
      << machine.value("os", std::string("?")) << ", "
      << machine.value("compiler", std::string("?")) << " ("
      << machine.value("build_type", std::string("?")) << ").\n";
  out << "- Every case is `cases/<id>/scenario.yaml` (`rcmik track --scenario` reruns it); every "
         "run's points.csv and geometry.csv are in `cases/<id>/<solver>_<off|on>/`. How the "
         "families are generated: docs/suite.md.\n";
  // Runs a solver refused at setup: not run, not in the tables below.
  std::map<std::pair<std::string, std::string>, std::pair<int, std::string>> refusals;
  for (const Json& c : *report.cases_with_times) {
    if (!c.contains("refused")) continue;
    for (const Json& r : c["refused"]) {
      auto& entry = refusals[{r["solver"].get<std::string>(), c["robot"].get<std::string>()}];
      entry.first += 1;
      entry.second = r["refused"].get<std::string>();
    }
  }
  for (const auto& [key, entry] : refusals) {
    out << "- Refused at setup, not run (not in the tables): `" << key.first << "` on `"
        << key.second << "`, " << entry.first << " run(s): " << entry.second << "\n";
  }
  out << "\n";

  auto header = [&](const std::string& first) {
    out << "| " << first << " |";
    for (const std::string& f : families) out << " " << f << " |";
    out << "\n|---|";
    for (std::size_t i = 0; i < families.size(); ++i) out << "---|";
    out << "\n";
  };

  out << "## Success rate\n\n"
         "Points converged / points, in %, optimisation off / on (a `fallback` point, met by an "
         "NLP's restoration phase, is not counted as converged). On `conflict` the first point "
         "of every case was drawn so that it cannot be met; later points of a case may be, so "
         "a few points converge there.\n\n";
  header("solver");
  for (const std::string& s : solvers) {
    out << "| " << s << " |";
    for (const std::string& f : families) {
      const Cell& off = cells[{f, s, false}];
      const Cell& on = cells[{f, s, true}];
      out << " " << Percent(off.converged, off.points) << " / " << Percent(on.converged, on.points)
          << " |";
    }
    out << "\n";
  }
  out << "\n## Cases fully tracked\n\nCases whose every point converged, off / on, out of "
      << suite["cases_per_robot_and_family"].get<int>() * static_cast<int>(suite["robots"].size())
      << " per family.\n\n";
  header("solver");
  for (const std::string& s : solvers) {
    out << "| " << s << " |";
    for (const std::string& f : families) {
      out << " " << cells[{f, s, false}].fully << " / " << cells[{f, s, true}].fully << " |";
    }
    out << "\n";
  }
  out << "\n## Manipulability\n\nAverage m over the runs (off / on), then the median relative "
         "change of a case's average m with optimisation, over the cases fully tracked both "
         "off and on (their number in brackets).\n\n";
  header("solver");
  for (const std::string& s : solvers) {
    out << "| " << s << " |";
    for (const std::string& f : families) {
      const Cell& off = cells[{f, s, false}];
      const Cell& on = cells[{f, s, true}];
      const std::vector<double>& change = m_change[{f, s}];
      out << " " << (off.cases ? Format("%.3f", off.m_sum / off.cases) : "-") << " / "
          << (on.cases ? Format("%.3f", on.m_sum / on.cases) : "-") << ", "
          << (change.empty() ? std::string("-") : Format("%+.1f%%", 100.0 * Median(change))) << " ("
          << change.size() << ") |";
    }
    out << "\n";
  }

  out << "\n## Conflict family: what each solver keeps\n\n"
         "Median over cases of a run's largest RCM error (mm) and largest pose error "
         "(|log6|), per variant: `orientation` (the tip turned 90-120 deg about an axis "
         "perpendicular to the shaft) and `reach` (the path 1 m beyond the tip). A strict "
         "priority keeps the RCM (error within rcm_error_max = 0.01 mm by default) and gives up "
         "the pose.\n\n";
  out << "| solver | setting | orientation: RCM mm | orientation: pose | reach: RCM mm | reach: "
         "pose |\n|---|---|---|---|---|---|\n";
  for (const std::string& s : solvers) {
    for (bool on : {false, true}) {
      out << "| " << s << " | " << (on ? "on" : "off") << " |";
      for (const char* variant : {"orientation", "reach"}) {
        const Cell& v = conflict_variant[{variant, s, on}];
        if (v.cases == 0) {
          out << " - | - |";
          continue;
        }
        out << " " << Format("%.3g", 1e3 * Median(v.max_rcm)) << " | "
            << Format("%.3g", Median(v.max_pose)) << " |";
      }
      out << "\n";
    }
  }

  out << "\n## Solve times\n\nPer point, microseconds, median / 95th percentile over every "
         "point of the family (optimisation on; off in the table after it), with "
      << ranks * jobs << " solves running at once.\n\n";
  for (bool on : {true, false}) {
    header(std::string("solver (") + (on ? "on" : "off") + ")");
    for (const std::string& s : solvers) {
      out << "| " << s << " |";
      for (const std::string& f : families) {
        const Cell& cell = cells[{f, s, on}];
        const TimingSummary t = SummariseTimes(cell.times);
        out << " "
            << (cell.times.empty() ? std::string("-")
                                   : Format("%.0f", t.median) + " / " + Format("%.0f", t.p95))
            << " |";
      }
      out << "\n";
    }
    out << "\n";
  }

  out << "## Statuses\n\nPoints per status over every family (off / on).\n\n| solver |";
  for (const std::string& name : status_names) out << " " << name << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < status_names.size(); ++i) out << "---|";
  out << "\n";
  for (const std::string& s : solvers) {
    out << "| " << s << " |";
    for (const std::string& name : status_names) {
      long long off = 0, on = 0;
      for (const std::string& f : families) {
        off += cells[{f, s, false}].statuses[name];
        on += cells[{f, s, true}].statuses[name];
      }
      out << " " << off << " / " << on << " |";
    }
    out << "\n";
  }

  out << "\n## Figures\n\n";
  if (report.figures.empty()) {
    out << "Not drawn: " << report.figures_not_drawn << "\n";
  }
  for (const cli::Figure& figure : report.figures) {
    out << "![" << figure.caption << "](" << figure.file << ")\n\n" << figure.caption << "\n\n";
  }
}

}  // namespace rcmik::suite
