#include "suite/suite_command.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>

#include "cli/build_info.h"
#include "cli/compare_command.h"
#include "cli/exit_codes.h"
#include "cli/figure_script.h"
#include "cli/track_command.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/problems/scenario.h"
#include "rcmik/solvers/registry.h"
#include "suite/scenario_generator.h"
#include "suite/suite_mpi.h"
#include "suite/suite_report.h"

namespace rcmik::suite {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using cli::UsageError;

std::string DefaultSuiteFile() { return cli::DataDir() + "/suites/default.yaml"; }

namespace {

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : separator) + item;
  return text;
}

// `where` names --solvers (a bad name: exit 2) or the suite file's key (a
// bad input file: exit 3, as its other keys).
std::vector<std::string> CheckedSolvers(const std::vector<std::string>& requested,
                                        const std::string& where, bool in_file) {
  if (requested.empty()) return SolverNames();
  try {
    cli::CheckSolverList(requested, where);
  } catch (const cli::UsageError& e) {
    if (in_file) throw InputError(e.what());
    throw;
  }
  return requested;
}

// What one rank's failure was, to be reported by rank 0.
enum class FailureKind : int { kNone = 0, kInput = 1, kUsage = 2, kInternal = 3 };

struct Failure {
  FailureKind kind = FailureKind::kNone;
  std::string message;
};

Failure Classify(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return {FailureKind::kInput, e.what()};
  } catch (const UsageError& e) {
    return {FailureKind::kUsage, e.what()};
  } catch (const std::exception& e) {
    return {FailureKind::kInternal, e.what()};
  } catch (...) {
    return {FailureKind::kInternal, "unknown exception"};
  }
}

[[noreturn]] void Throw(const Failure& failure) {
  if (failure.kind == FailureKind::kInput) throw InputError(failure.message);
  if (failure.kind == FailureKind::kUsage) throw UsageError(failure.message);
  throw std::runtime_error(failure.message);
}

// Solvers whose runs must not overlap in one process: Debian's Ipopt 3.11
// factorises with sequential MUMPS (libdmumps_seq), whose Fortran modules
// keep state shared by every instance (two ipopt solves in two threads crash
// in dmumps_load). Their runs take this lock; other solvers run alongside.
// Separate processes (MPI ranks) are not affected.
bool ThreadUnsafe(const std::string& solver) { return solver == "ipopt"; }
std::mutex thread_unsafe_mutex;

// One case: generate, write, load back, run every solver off and on.
Json RunCase(const SuiteSpec& spec, const CaseSpec& c, const std::vector<std::string>& solvers,
             const std::string& out) {
  const GeneratedCase generated = GenerateCase(spec, c);
  const std::string dir = out + "/cases/" + c.id;
  const std::string file = WriteCaseFiles(generated, dir);
  // The run uses the written file, so `rcmik track --scenario` reruns it exactly.
  const ScenarioInstance instance = InstantiateScenario(LoadScenario(file));
  const VectorX start = StartConfiguration(instance);  // once for all the case's runs
  Json runs = Json::array(), refused = Json::array();
  for (const std::string& solver : solvers) {
    for (bool manipulability : {false, true}) {
      // A solver that cannot take this case's stack (an NLP with more
      // equality rows than the chain has joints) is listed, not run.
      if (const std::string why = cli::SetupRefusal(instance, solver, manipulability);
          !why.empty()) {
        refused.push_back(
            {{"solver", solver}, {"manipulability", manipulability}, {"refused", why}});
        continue;
      }
      std::unique_lock<std::mutex> lock(thread_unsafe_mutex, std::defer_lock);
      if (ThreadUnsafe(solver)) lock.lock();
      const TrackResult result =
          cli::RunTrackScenario(instance, solver, manipulability,
                                dir + "/" + solver + (manipulability ? "_on" : "_off"), &start);
      if (lock.owns_lock()) lock.unlock();
      Json run = cli::SummaryJson(result);
      run.erase("scenario");
      Json times = Json::array();
      for (const PointRecord& p : result.points) times.push_back(p.solve_us);
      run["times_us"] = std::move(times);  // for suite.md; not written to suite.json
      runs.push_back(std::move(run));
    }
  }
  Json j;
  j["id"] = c.id;
  j["robot"] = spec.robots[static_cast<std::size_t>(c.robot)].name;
  j["family"] = ToString(c.family);
  if (!generated.variant.empty()) j["variant"] = generated.variant;
  j["index"] = c.index;
  j["seed"] = c.seed;
  j["scenario"] = "cases/" + c.id + "/scenario.yaml";
  j["runs"] = std::move(runs);
  if (!refused.empty()) j["refused"] = std::move(refused);
  return j;
}

// Runs tools/plot_suite.py on `json_file`; fills report.figures or the reason.
void DrawFigures(const SuiteArguments& args, const std::string& json_file, SuiteReport& report,
                 std::ostream& progress) {
  cli::DrawnFigures drawn =
      cli::DrawFigures({args.python, args.plot_script, "RCMIK_PLOT_SUITE_SCRIPT",
                        std::string(RCMIK_SOURCE_DIR) + "/tools/plot_suite.py"},
                       args.figures, args.out, {"--suite-json", json_file}, "suite", progress);
  report.figures = std::move(drawn.figures);
  report.figures_not_drawn = std::move(drawn.not_drawn);
}

void WriteFile(const std::string& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw UsageError("--out: cannot write " + file);
}

std::string CommandLine(const SuiteArguments& args, const std::string& suite_file, int jobs,
                        int ranks) {
  std::string command = ranks > 1 ? "mpirun -np " + std::to_string(ranks) + " rcmik suite"
                                  : std::string("rcmik suite");
  command += " --suite " + suite_file;
  if (!args.solvers.empty()) command += " --solvers " + Join(args.solvers, " ");
  if (args.cases) command += " --cases " + std::to_string(*args.cases);
  if (args.seed) command += " --seed " + std::to_string(*args.seed);
  command += " --jobs " + std::to_string(jobs) + " --out " + args.out;
  if (!args.figures) command += " --no-figures";
  return command;
}

}  // namespace

Json RunSuite(const SuiteArguments& args, std::ostream& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  MpiSession mpi;  // before anything a rank could fail on alone
  const bool root = mpi.rank() == 0;

  // Everything checked identically on every rank before the first case.
  const std::string suite_file = args.suite.empty() ? DefaultSuiteFile() : args.suite;
  if (args.cases && (*args.cases < 1 || *args.cases > kMaxSuiteCases)) {
    throw UsageError("--cases: must be between 1 and " + std::to_string(kMaxSuiteCases) + " (got " +
                     std::to_string(*args.cases) + ")");
  }
  if (args.seed && (*args.seed < 0 || *args.seed > 4294967295LL)) {
    throw UsageError("--seed: must be between 0 and 4294967295 (got " + std::to_string(*args.seed) +
                     ")");
  }
  if (args.jobs && *args.jobs < 1) {
    throw UsageError("--jobs: must be >= 1 (got " + std::to_string(*args.jobs) + ")");
  }
  if (args.out.empty()) throw UsageError("--out: must not be empty");
  SuiteSpec spec = LoadSuiteFile(suite_file);
  if (args.seed) spec.seed = static_cast<std::uint32_t>(*args.seed);
  const int cases_per = args.cases.value_or(spec.cases);
  const std::vector<std::string> solvers =
      args.solvers.empty() ? CheckedSolvers(spec.solvers, suite_file + ": solvers", true)
                           : CheckedSolvers(args.solvers, "--solvers", false);
  const int jobs =
      args.jobs.value_or(std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  const std::vector<CaseSpec> cases = EnumerateCases(spec, cases_per);

  // This rank's share: case i on rank i mod K (the families alternate, so
  // every rank gets a similar mix of cheap and expensive cases).
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(mpi.size())) == mpi.rank()) mine.push_back(i);
  }
  std::vector<Json> results(mine.size());
  Failure failure;
  try {
    std::error_code error;
    fs::create_directories(args.out, error);
    if (error) throw UsageError("--out: cannot create " + args.out + ": " + error.message());
    if (root) {  // no stale result presented as this run's
      for (const char* name : {"suite.json", "suite.md"})
        fs::remove(fs::path(args.out) / name, error);
    }
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    std::exception_ptr first_error;
    std::size_t done = 0;
    const std::string rank_text =
        mpi.size() > 1 ? " rank " + std::to_string(mpi.rank()) : std::string();
    auto worker = [&] {
      for (;;) {
        const std::size_t k = next.fetch_add(1);
        if (k >= mine.size() || stop) return;
        const CaseSpec& c = cases[mine[k]];
        const auto start = std::chrono::steady_clock::now();
        try {
          Json result = RunCase(spec, c, solvers, args.out);
          int converged = 0, points = 0;
          const int runs = static_cast<int>(result["runs"].size());
          for (const Json& run : result["runs"]) {
            converged += run["converged"].get<int>();
            points += run["points"].get<int>();
          }
          const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
          std::lock_guard<std::mutex> lock(mutex);
          results[k] = std::move(result);
          char line[128];
          std::snprintf(line, sizeof(line),
                        ": %d/%d points converged over its %d runs (solvers, off and on), %.1f s",
                        converged, points, runs, elapsed.count());
          progress << "rcmik suite" << rank_text << ": [" << ++done << "/" << mine.size() << "] "
                   << c.id << line << "\n"
                   << std::flush;
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!first_error) first_error = std::current_exception();
          stop = true;
          return;
        }
      }
    };
    std::vector<std::thread> threads;
    const int threads_here = std::min<int>(jobs, std::max<int>(1, static_cast<int>(mine.size())));
    for (int t = 0; t < threads_here; ++t) threads.emplace_back(worker);
    for (std::thread& thread : threads) thread.join();
    if (first_error) std::rethrow_exception(first_error);
  } catch (...) {
    failure = Classify(std::current_exception());
  }

  // Gather on rank 0: {"failure", "message", "cases"} of every rank.
  Json mine_json;
  mine_json["failure"] = static_cast<int>(failure.kind);
  mine_json["message"] = failure.message;
  mine_json["cases"] = Json::array();
  if (failure.kind == FailureKind::kNone) {
    for (std::size_t k = 0; k < mine.size(); ++k) mine_json["cases"].push_back(results[k]);
  }
  results.clear();
  const std::vector<std::string> gathered = mpi.Gather(mine_json.dump());
  Failure overall;
  std::vector<Json> all(cases.size());
  if (root) {
    for (int r = 0; r < mpi.size() && overall.kind == FailureKind::kNone; ++r) {
      const Json part = Json::parse(gathered[static_cast<std::size_t>(r)]);
      const auto kind = static_cast<FailureKind>(part["failure"].get<int>());
      if (kind != FailureKind::kNone) {
        overall = {kind, (mpi.size() > 1 ? "rank " + std::to_string(r) + ": " : std::string()) +
                             part["message"].get<std::string>()};
        break;
      }
      std::size_t k = 0;
      for (std::size_t i = static_cast<std::size_t>(r); i < cases.size();
           i += static_cast<std::size_t>(mpi.size())) {
        all[i] = part["cases"].at(k++);
      }
    }
  }
  const int status = mpi.Broadcast(static_cast<int>(overall.kind));
  if (status != 0) {
    if (root) Throw(overall);
    if (failure.kind != FailureKind::kNone) Throw(failure);
    Throw({static_cast<FailureKind>(status), "another rank failed (see rank 0's message)"});
  }
  if (!root) return Json();

  // Rank 0 writes suite.json and suite.md (temporary names, renamed when complete).
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall_start;
  Json machine = cli::MachineJson();
  Json suite;
  suite["file"] = suite_file;
  suite["description"] = spec.description;
  suite["seed"] = spec.seed;
  suite["cases"] = static_cast<int>(cases.size());
  suite["cases_per_robot_and_family"] = cases_per;
  suite["points"] = spec.points;
  suite["robots"] = Json::array();
  for (const RobotSpec& robot : spec.robots) suite["robots"].push_back(robot.name);
  suite["families"] = Json::array();
  for (Family family : spec.families) suite["families"].push_back(ToString(family));
  suite["solvers"] = solvers;
  Json run;
  run["command"] = CommandLine(args, suite_file, jobs, mpi.size());
  run["ranks"] = mpi.size();
  run["jobs_per_rank"] = jobs;
  run["wall_time_s"] = wall.count();
  Json document;
  document["machine"] = machine;
  document["suite"] = suite;
  document["run"] = run;
  document["cases"] = Json::array();
  SuiteReport report;
  for (Json& c : all) {
    Json copy = c;
    for (Json& r : copy["runs"]) r.erase("times_us");
    document["cases"].push_back(std::move(copy));
  }
  const std::string json_file = args.out + "/suite.json";
  const std::string json_tmp = json_file + ".incomplete";
  WriteFile(json_tmp, document.dump(2) + "\n");
  DrawFigures(args, json_tmp, report, progress);
  report.document = &document;
  report.cases_with_times = &all;
  std::ostringstream markdown;
  WriteSuiteMarkdown(report, markdown);
  WriteFile(args.out + "/suite.md.incomplete", markdown.str());
  std::error_code error;
  fs::rename(args.out + "/suite.md.incomplete", args.out + "/suite.md", error);
  if (!error) fs::rename(json_tmp, json_file, error);
  if (error) throw UsageError("--out: cannot rename into " + json_file + ": " + error.message());
  progress << "rcmik suite: wrote " << json_file << " and " << args.out << "/suite.md ("
           << cases.size() << " cases, " << mpi.size() << " rank(s) x " << jobs << " job(s))\n";
  return document;
}

}  // namespace rcmik::suite
