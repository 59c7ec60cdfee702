// Soak run (issue 6, part 5): tracks a long, slow RCM helix on KC-2 with
// each of the given solvers and checks that nothing degrades over the run:
// no non-finite value, no joint-limit violation (the solver's own q,
// SolveResult::limit_violation, and the returned q), no drift of the RCM error
// (first vs last window of points) and no memory growth (RSS at 10% vs 100%
// of the run). Prints one JSON object per solver; exits 1 if a check fails.
//
//   rcmik_soak [--points N] [--lap L] [--solvers hqp,wqp,nsp]
//
// The path is kc2_helix_rcm's helix (eq. 22, four turns) sampled with L
// points (default 2000: 0.44 mm apart), followed forwards, then backwards,
// and so on until N points (default 100,000: 50 traversals), so consecutive
// points are always close and the arm goes over the same poses many times
// (any drift of its self-motion would show). The helix's first point is a
// 2.8 rad reorientation from q0; the run starts, as the scenario says
// (start: first_point), from that point solved once from q0. Points are
// tracked with TrackPath in chunks of 1000 (a chunk's records are freed
// before the next), each chunk seeded with the last converged q.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"

namespace rcmik {
namespace {

constexpr int kChunk = 1000;
// Allowed RSS growth between 10% and 100% of a run (allocator slack).
constexpr double kMaxGrowthMb = 4.0;

double ResidentMb() {
  long pages = 0, resident = 0;
  std::ifstream("/proc/self/statm") >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / 1048576.0;
}

double PeakResidentMb() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

struct Window {
  double sum = 0.0, max = 0.0;
  int count = 0;
  void Add(double v) {
    sum += v;
    max = std::max(max, v);
    ++count;
  }
  double mean() const { return count > 0 ? sum / count : 0.0; }
};

bool InsideLimits(const Model& model, const VectorX& q) {
  return ((q - model.lower_limits()).array() >= 0.0).all() &&
         ((model.upper_limits() - q).array() >= 0.0).all();
}

// Tracks `path` with `solver_name` from `start`; returns the figures and
// sets `ok` to false if a check fails.
nlohmann::ordered_json Soak(const std::string& solver_name, ScenarioInstance& chunk,
                            const std::vector<Pose>& lap, int points, const VectorX& start,
                            bool& ok) {
  // Point i of the back-and-forth path: period 2 (L - 1).
  const int lap_points = static_cast<int>(lap.size());
  const auto lap_index = [&](int i) {
    const int k = i % (2 * (lap_points - 1));
    return k < lap_points ? k : 2 * (lap_points - 1) - k;
  };
  const int window = std::min(1000, std::max(1, points / 10));
  const double tolerance = chunk.scenario.solver.rcm_error_max;
  auto solver = CreateSolver(solver_name);
  solver->Setup(chunk.model, chunk.rcm, chunk.scenario.solver);
  chunk.scenario.q0 = start;
  Window first, last, all;
  // violations: points whose solver's own q left the limits before Solve's
  // final clamp (SolveResult::limit_violation); outside: returned q outside
  // the limits (Solve clamps it, so a non-zero count is a bug of Solve).
  int converged = 0, non_finite = 0, violations = 0, outside = 0, clamps = 0, done = 0;
  long iterations = 0;
  double max_pose_error = 0.0, rss_at_10 = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int begin = 0; begin < points; begin += kChunk) {
    const int end = std::min(points, begin + kChunk);
    chunk.path.clear();
    for (int i = begin; i < end; ++i) chunk.path.push_back(lap[lap_index(i)]);
    const TrackResult result = TrackPath(*solver, chunk);
    for (const PointRecord& p : result.points) {
      const int i = done++;
      const bool finite = p.q.allFinite() && std::isfinite(p.rcm_error_m) &&
                          std::isfinite(p.pose_error) && std::isfinite(p.manipulability);
      non_finite += finite ? 0 : 1;
      violations += p.limit_violation ? 1 : 0;
      outside += InsideLimits(chunk.model, p.q) ? 0 : 1;
      clamps += p.limit_clamps;
      iterations += p.iterations;
      if (p.status == SolveStatus::kConverged) {
        ++converged;
        chunk.scenario.q0 = p.q;  // the next chunk starts from the last converged q
      }
      all.Add(p.rcm_error_m);
      if (i < window) first.Add(p.rcm_error_m);
      if (i >= points - window) last.Add(p.rcm_error_m);
      max_pose_error = std::max(max_pose_error, p.pose_error);
      if (i + 1 == std::max(1, points / 10)) rss_at_10 = ResidentMb();
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rss_at_100 = ResidentMb();
  // No drift: the last window is still within tolerance and its mean is no
  // more than twice the first window's (plus 0.1 um for errors near zero).
  const bool no_drift = last.max < tolerance && last.mean() <= 2.0 * first.mean() + 1e-7;
  const bool no_growth = rss_at_100 - rss_at_10 < kMaxGrowthMb;
  const bool pass = non_finite == 0 && violations == 0 && outside == 0 && no_drift && no_growth;
  ok = ok && pass;

  nlohmann::ordered_json j;
  j["solver"] = solver_name;
  j["points"] = points;
  j["lap_points"] = lap_points;
  j["converged"] = converged;
  j["avg_iterations"] = static_cast<double>(iterations) / points;
  j["non_finite"] = non_finite;
  j["joint_limit_violations"] = violations;
  j["returned_outside_limits"] = outside;
  j["limit_clamps"] = clamps;
  j["rcm_error_m"] = {{"max", all.max},         {"mean", all.mean()},
                      {"window", window},       {"first_mean", first.mean()},
                      {"first_max", first.max}, {"last_mean", last.mean()},
                      {"last_max", last.max}};
  j["max_pose_error"] = max_pose_error;
  j["rss_mb"] = {{"at_10_percent", rss_at_10},
                 {"at_100_percent", rss_at_100},
                 {"peak_process", PeakResidentMb()}};
  j["seconds"] = seconds;
  j["checks"] = {{"no_non_finite", non_finite == 0},
                 {"no_violations", violations == 0},
                 {"returned_inside_limits", outside == 0},
                 {"no_rcm_drift", no_drift},
                 {"no_memory_growth", no_growth}};
  j["pass"] = pass;
  return j;
}

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
  return parts;
}

}  // namespace
}  // namespace rcmik

int main(int argc, char** argv) {
  using namespace rcmik;
  int points = 100000;
  int lap = 2000;
  std::vector<std::string> solvers = {"hqp", "wqp", "nsp"};
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string flag = argv[a];
    if (flag == "--points") {
      points = std::atoi(argv[a + 1]);
    } else if (flag == "--lap") {
      lap = std::atoi(argv[a + 1]);
    } else if (flag == "--solvers") {
      solvers = Split(argv[a + 1]);
    } else {
      std::cerr << "rcmik_soak: unknown flag " << flag << " (--points N, --lap L, --solvers a,b)\n";
      return 2;
    }
  }
  if (argc % 2 == 0 || points < 10 || lap < 2) {
    std::cerr << "rcmik_soak: usage: rcmik_soak [--points N >= 10] [--lap L >= 2] "
                 "[--solvers hqp,wqp,nsp]\n";
    return 2;
  }
  try {
    Scenario scenario = LoadScenario(std::string(RCMIK_DATA_DIR) + "/scenarios/kc2_helix_rcm.yaml");
    scenario.solver.max_time_ms = 1000.0;  // iterations decide, not the machine's load
    ScenarioInstance chunk = InstantiateScenario(scenario, lap);
    const std::vector<Pose> lap_path = chunk.path;

    // The start: kc2_helix_rcm's `start: first_point`, the first point solved
    // once from q0 (rcmik/solvers/tracking.h StartConfiguration). The chunks then
    // start from their q0, which Soak sets to the last converged q.
    const VectorX start = StartConfiguration(chunk);
    chunk.scenario.start = StartMode::kQ0;
    bool ok = true;
    for (const std::string& name : solvers) {
      std::cout << Soak(name, chunk, lap_path, points, start, ok).dump() << std::endl;
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "rcmik_soak: " << e.what() << "\n";
    return 1;
  }
}
