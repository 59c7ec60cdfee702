// Independent-target IK in TRAC-IK's protocol (issue 15, docs/global_ik.md):
// for every chain of data/urdf that has a `<chain>_helix_rcm.yaml` scenario
// (base, tip, shaft frames and trocar taken from it), reachable targets are
// sampled by forward kinematics of seeded random configurations within the
// limits (JointSampler); with the RCM, each random configuration is first
// projected onto the trocar constraint (damped Gauss-Newton on the RCM
// residual, joints clamped to the limits; kept if the RCM error is below
// 1e-10 m with the trocar inside the shaft). Every target is solved from the
// nominal configuration (joint-range midpoints, as TRAC-IK's test does) with
// max_time_ms, pose (and RCM) tolerance 1e-5, manipulability optimisation off.
// Success: status converged or fallback (both meet the tolerances by forward
// kinematics). A plain program, not Google Benchmark.
//
//   global_ik_benchmark [--targets N] [--max-time-ms MS] [--solvers a,b,...]
//                       [--chains a,b,...] [--rcm off|on|both] [--seed S]
//                       [--random-seeds] [--verbose] [--csv FILE]
//
// Prints a Markdown table (chain, RCM, solver, targets, success %, mean and
// median solve time in us, mean restarts) and, with --csv, the same as CSV.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/joint_sampler.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/global/global_solvers.h"
#include "rcmik/solvers/registry.h"
#include "rcmik/solvers/tracking.h"

namespace {

using namespace rcmik;

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct Options {
  int targets = 1000;
  double max_time_ms = 5.0;
  std::vector<std::string> solvers = {"hqp_restart", "restart:nsp", "nlopt_restart",
                                      "restart:ceres", "race"};
  std::vector<std::string> chains;  // empty: all
  std::string rcm = "both";
  std::uint32_t seed = 42;
  bool random_seeds = false;
  bool verbose = false;  // one line per failed target on stderr
  std::string csv;
};

[[noreturn]] void Usage(const std::string& message) {
  std::cerr << "global_ik_benchmark: " << message << "\n";
  std::exit(2);
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(flag + ": missing value");
      return argv[++i];
    };
    if (flag == "--targets") {
      o.targets = std::atoi(value().c_str());
    } else if (flag == "--max-time-ms") {
      o.max_time_ms = std::atof(value().c_str());
    } else if (flag == "--solvers") {
      o.solvers = Split(value());
    } else if (flag == "--chains") {
      o.chains = Split(value());
    } else if (flag == "--rcm") {
      o.rcm = value();
    } else if (flag == "--seed") {
      o.seed = static_cast<std::uint32_t>(std::atol(value().c_str()));
    } else if (flag == "--random-seeds") {
      o.random_seeds = true;
    } else if (flag == "--verbose") {
      o.verbose = true;
    } else if (flag == "--csv") {
      o.csv = value();
    } else {
      Usage("unknown flag " + flag);
    }
  }
  if (o.targets < 1) Usage("--targets: must be >= 1");
  if (!(o.max_time_ms > 0.0)) Usage("--max-time-ms: must be > 0");
  if (o.rcm != "off" && o.rcm != "on" && o.rcm != "both") Usage("--rcm: off, on or both");
  return o;
}

// Moves q onto the RCM constraint (the shaft through the trocar), within the
// limits. True if the RCM error ends below 1e-10 m with the trocar between
// the shaft's ends (fraction in [0.05, 0.95]).
bool ProjectOntoRcm(const Model& model, const RcmGeometry& rcm, Data& data, RcmState& state,
                    VectorX& q) {
  for (int k = 0; k < 100; ++k) {
    ForwardKinematics(model, data, q);
    if (!ComputeRcm(model, data, rcm, state)) return false;
    if (state.error < 1e-10) return state.shaft_fraction >= 0.05 && state.shaft_fraction <= 0.95;
    const Eigen::Matrix3d gram =
        state.J_rcm * state.J_rcm.transpose() + 1e-9 * Eigen::Matrix3d::Identity();
    q += state.J_rcm.transpose() * gram.ldlt().solve(state.residual_B);
    q = q.cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());
  }
  return false;
}

struct Row {
  std::string chain, solver;
  bool rcm = false;
  int targets = 0, solved = 0, converged = 0;
  double mean_us = 0.0, median_us = 0.0, p95_us = 0.0, mean_restarts = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  const Options options = Parse(argc, argv);
  const std::string data_dir = RCMIK_DATA_DIR;
  std::vector<std::string> chains = options.chains;
  if (chains.empty()) {
    for (const auto& entry : std::filesystem::directory_iterator(data_dir + "/urdf")) {
      const std::string chain = entry.path().stem().string();
      if (std::filesystem::exists(data_dir + "/scenarios/" + chain + "_helix_rcm.yaml")) {
        chains.push_back(chain);
      }
    }
    std::sort(chains.begin(), chains.end());
  }
  std::vector<bool> rcm_settings;
  if (options.rcm != "on") rcm_settings.push_back(false);
  if (options.rcm != "off") rcm_settings.push_back(true);

  std::vector<Row> rows;
  for (const std::string& chain : chains) {
    const Scenario scenario = LoadScenario(data_dir + "/scenarios/" + chain + "_helix_rcm.yaml");
    const ScenarioInstance instance = InstantiateScenario(scenario, 1);
    const Model& model = instance.model;
    for (bool with_rcm : rcm_settings) {
      const std::optional<RcmGeometry> rcm = with_rcm ? instance.rcm : std::nullopt;
      // Targets and seeds: deterministic for the seed.
      std::vector<Pose> targets;
      std::vector<VectorX> seeds;
      JointSampler sampler(model, options.seed);
      JointSampler seed_sampler(model, options.seed + 1000);
      Data data(model);
      RcmState state(model);
      int draws = 0;
      while (static_cast<int>(targets.size()) < options.targets && draws < 1000 * options.targets) {
        ++draws;
        VectorX q = sampler.Next();
        if (rcm && !ProjectOntoRcm(model, *rcm, data, state, q)) continue;
        ForwardKinematics(model, data, q);
        targets.push_back(data.X_BF[static_cast<std::size_t>(model.tip_frame())]);
        seeds.push_back(options.random_seeds ? seed_sampler.Next() : NominalConfiguration(model));
      }
      SolverSettings settings;
      settings.max_time_ms = options.max_time_ms;
      settings.manipulability = false;
      settings.max_error = 1e-5;
      settings.rcm_error_max = 1e-5;
      for (const std::string& name : options.solvers) {
        auto solver = CreateSolver(name);
        solver->Setup(model, rcm, settings);
        SolveResult result;
        Row row;
        row.chain = chain;
        row.solver = name;
        row.rcm = with_rcm;
        row.targets = static_cast<int>(targets.size());
        std::vector<double> times;
        double restarts = 0.0;
        for (std::size_t t = 0; t < targets.size(); ++t) {
          solver->Solve(targets[t], seeds[t], result);
          const bool ok =
              result.status == SolveStatus::kConverged || result.status == SolveStatus::kFallback;
          row.solved += ok ? 1 : 0;
          row.converged += result.status == SolveStatus::kConverged ? 1 : 0;
          times.push_back(result.solve_time_us);
          restarts += LastRestarts(*solver);
          if (!ok && options.verbose) {
            std::cerr << "  target " << t << ": " << ToString(result.status) << ", pose error "
                      << result.pose_error << ", RCM error " << result.rcm_error << ", "
                      << result.iterations << " iterations, " << result.solve_time_us << " us, "
                      << LastRestarts(*solver) << " restarts\n";
          }
        }
        const TimingSummary timing = SummariseTimes(times);
        row.mean_us = timing.mean;
        row.median_us = timing.median;
        row.p95_us = timing.p95;
        row.mean_restarts = restarts / std::max<std::size_t>(1, targets.size());
        std::cerr << chain << (with_rcm ? " rcm " : " free ") << name << ": " << row.solved << "/"
                  << row.targets << ", median " << row.median_us << " us\n";
        rows.push_back(row);
      }
    }
  }

  std::cout << "| chain | RCM | solver | targets | success | mean us | median us | p95 us | "
               "restarts |\n|---|---|---|---|---|---|---|---|---|\n"
            << std::fixed;
  for (const Row& r : rows) {
    std::cout << "| " << r.chain << " | " << (r.rcm ? "yes" : "no") << " | `" << r.solver << "` | "
              << r.targets << " | " << std::setprecision(2)
              << 100.0 * r.solved / std::max(1, r.targets) << "% | " << std::setprecision(0)
              << r.mean_us << " | " << r.median_us << " | " << r.p95_us << " | "
              << std::setprecision(2) << r.mean_restarts << " |\n";
  }
  if (!options.csv.empty()) {
    std::ofstream out(options.csv);
    out << "chain,rcm,solver,targets,solved,converged,success_rate,mean_us,median_us,p95_us,"
           "mean_restarts\n"
        << std::setprecision(10);
    for (const Row& r : rows) {
      out << r.chain << ',' << (r.rcm ? 1 : 0) << ',' << r.solver << ',' << r.targets << ','
          << r.solved << ',' << r.converged << ',' << static_cast<double>(r.solved) / r.targets
          << ',' << r.mean_us << ',' << r.median_us << ',' << r.p95_us << ',' << r.mean_restarts
          << "\n";
    }
  }
  return 0;
}
