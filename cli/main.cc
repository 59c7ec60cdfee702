// The rcmik command line. CLI11 lives in this translation unit only (it is
// slow to compile); each subcommand is a plain function in its own file.
#include <CLI/CLI.hpp>
#include <iostream>
#include <limits>

#include "cli/compare_command.h"
#include "cli/exit_codes.h"
#include "cli/ik_command.h"
#include "cli/kinematics_command.h"
#include "cli/track_command.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/problems/number.h"
#include "suite/suite_command.h"

int main(int argc, char** argv) {
  using namespace rcmik::cli;
  CLI::App app{"rcmik: constrained inverse kinematics of surgical robots"};
  app.require_subcommand(1);

  KinematicsArguments kin;
  CLI::App* kinematics =
      app.add_subcommand("kinematics",
                         "JSON report of a chain at one configuration: tip pose, Jacobian, "
                         "manipulability and its gradient, and the RCM with --trocar");
  kinematics->add_option("--urdf", kin.urdf, "URDF file")->required();
  kinematics->add_option("--base", kin.base, "base link of the chain")->required();
  kinematics->add_option("--tip", kin.tip, "tip link of the chain")->required();
  kinematics->add_option("--q", kin.q, "joint values v1,v2,... in chain order (rad, m)")
      ->required();
  kinematics->add_option("--trocar", kin.trocar, "trocar x,y,z in the base frame (m)");
  kinematics->add_option("--shaft-from", kin.shaft_from, "link whose origin is p_pre");
  kinematics->add_option("--shaft-to", kin.shaft_to, "link whose origin is p_post");

  TrackArguments track_args;
  CLI::App* track = app.add_subcommand(
      "track", "follow a scenario's path point by point with one solver; prints a JSON summary");
  track->add_option("--scenario", track_args.scenario, "scenario file (YAML)")->required();
  track->add_option("--solver", track_args.solver, "solver name (see rcmik solvers)")->required();
  track->add_option("--manipulability", track_args.manipulability,
                    "on|off: override the scenario's manipulability optimisation");
  int track_points = 0;
  CLI::Option* track_points_option = track->add_option(
      "--points", track_points,
      "number of path points (overrides N, >= 1; a CSV path keeps at most its own)");
  track->add_option("--out", track_args.out, "directory for points.csv and geometry.csv");

  CompareArguments compare_args;
  CLI::App* compare = app.add_subcommand(
      "compare",
      "the seven solver families, manipulability optimisation off and on, on the paper's four "
      "scenarios, the conflict and the task-stack scenarios (or --scenarios): points.csv per "
      "run, summary.json, results.md and figures in --out");
  compare->add_option("--scenarios", compare_args.scenarios,
                      "scenario files (default: the paper's four, kc1_conflict_rcm, "
                      "kc2_helix_tissue_plane, kc1_helix_sphere and kc2_helix_breathing in "
                      "$RCMIK_DATA_DIR/scenarios)");
  compare->add_option(
      "--solvers", compare_args.solvers,
      "solver names (default: the seven families, `rcmik solvers` lists them first)");
  int compare_points = 0;
  CLI::Option* compare_points_option =
      compare->add_option("--points", compare_points,
                          "number of path points of every scenario (overrides N, >= 1; a CSV path "
                          "keeps at most its own)");
  double compare_max_time_ms = 0.0;
  CLI::Option* compare_max_time_option =
      compare->add_option("--max-time-ms", compare_max_time_ms,
                          "time budget per path point, ms (overrides every scenario's, > 0)");
  compare->add_option("--out", compare_args.out, "output directory (default: results)");
  bool no_figures = false;
  compare->add_flag("--no-figures", no_figures, "do not run tools/plot_results.py");

  IkArguments ik_args;
  CLI::App* ik = app.add_subcommand(
      "ik", "independent target poses, each solved within a time budget (restarts, racing)");
  ik->add_option("--urdf", ik_args.urdf, "URDF file")->required();
  ik->add_option("--base", ik_args.base, "base link of the chain")->required();
  ik->add_option("--tip", ik_args.tip, "tip link of the chain")->required();
  ik->add_option("--targets", ik_args.targets, "CSV of target poses x,y,z,qw,qx,qy,qz")->required();
  ik->add_option("--seeds", ik_args.seeds, "CSV of one seed (n joint values) per target");
  ik->add_option("--solver", ik_args.solver,
                 std::string("solver name (default: ") + kDefaultIkSolver + ")");
  ik->add_option("--max-time-ms", ik_args.max_time_ms, "time budget per target, ms (default 5)");
  ik->add_option("--tolerance", ik_args.tolerance, "pose and RCM tolerance (default 1e-5)");
  ik->add_option("--trocar", ik_args.trocar, "trocar x,y,z in the base frame (m): RCM constraint");
  ik->add_option("--shaft-from", ik_args.shaft_from, "link whose origin is p_pre");
  ik->add_option("--shaft-to", ik_args.shaft_to, "link whose origin is p_post");
  ik->add_option("--tasks", ik_args.tasks,
                 "task stack as a scenario file's tasks: value, e.g. '[[rcm], [position]]'");
  ik->add_option("--constraints", ik_args.constraints,
                 "inequalities held at every level, as a scenario file's constraints: value");
  ik->add_option("--manipulability", ik_args.manipulability,
                 "on|off: manipulability optimisation (default off)");
  ik->add_option("--out", ik_args.out, "directory for results.csv");

  rcmik::suite::SuiteArguments suite_args;
  CLI::App* suite = app.add_subcommand(
      "suite",
      "generated RCM scenario families on many robots, every solver off and on, on a "
      "thread pool and over MPI ranks: suite.json, suite.md and every case in --out");
  suite->add_option("--suite", suite_args.suite,
                    "suite file (default: $RCMIK_DATA_DIR/suites/default.yaml; without the "
                    "variable, the data directory rcmik was built with)");
  suite->add_option("--solvers", suite_args.solvers, "solver names (default: the suite file's)");
  suite->add_option("--cases", suite_args.cases, "cases per robot and family (>= 1)");
  suite->add_option("--seed", suite_args.seed, "suite seed (0 .. 2^32-1)");
  suite->add_option("--jobs", suite_args.jobs, "threads per process (default: the cores)");
  suite->add_option("--out", suite_args.out, "output directory (default: suite_results)");
  suite->add_flag(
      "--no-figures", [&suite_args](std::int64_t) { suite_args.figures = false; },
      "do not run tools/plot_suite.py");

  CLI::App* solvers = app.add_subcommand("solvers", "list the registered solvers");

  // An option given without its value takes the next option as one (CLI11:
  // `compare --scenarios --solvers hqp` read "--solvers" as a scenario file).
  // No value of an rcmik option starts with "--": refused, naming the option.
  const CLI::Validator not_an_option(
      [](std::string& value) {
        return value.rfind("--", 0) == 0 ? "expected a value, got the option " + value
                                         : std::string();
      },
      "", "not an option");
  // An empty value was read as the option left out (--manipulability "" as
  // the scenario's setting, --tasks "" as the paper's stack), an empty --out
  // wrote nothing: all silently.
  const CLI::Validator not_empty(
      [](std::string& value) { return value.empty() ? "must not be empty" : std::string(); }, "",
      "not empty");
  for (CLI::App* sub : app.get_subcommands({})) {
    for (CLI::Option* option : sub->get_options({})) {
      if (option->get_type_size() != 0 && !option->get_lnames().empty() &&
          option->get_lnames().front() != "help") {
        option->check(not_an_option);
        option->check(not_empty);
      }
    }
  }
  // CLI11 reads 0x10 as 16 and 010 as 8 (hexadecimal and octal): a count
  // is decimal digits with an optional sign (ParseInteger), handed on
  // without leading zeros, within the range of the option's type (CLI11's
  // own message past it had been "Could not convert: --points = 2147483648").
  auto decimal_integer = [](long long max) {
    return CLI::Validator(
        [max](std::string& value) {
          if (value.empty()) return std::string("must not be empty");
          long long parsed = 0;
          const rcmik::IntegerText read = rcmik::ParseInteger(value, parsed);
          if (read == rcmik::IntegerText::kNotAnInteger) {
            return "expected a decimal integer, got '" + value + "'";
          }
          // CLI11 saturates a value past the 64-bit range (--seed 1e23's
          // digits had been reported as 9223372036854775807).
          if (read == rcmik::IntegerText::kOutOfRange || parsed > max || parsed < -max - 1) {
            return "'" + value + "' is out of range (at most " + std::to_string(max) + ")";
          }
          value = std::to_string(parsed);
          return std::string();
        },
        "", "decimal integer");
  };
  // A number as scenario files and --q read it (ParseNumber: no hexadecimal).
  const CLI::Validator decimal_number(
      [](std::string& value) {
        double parsed = 0.0;
        return rcmik::ParseNumber(value, parsed) ? std::string()
                                                 : "expected a decimal number, got '" + value + "'";
      },
      "", "decimal number");
  for (CLI::Option* option : {track_points_option, compare_points_option,
                              suite->get_option("--cases"), suite->get_option("--jobs")}) {
    option->transform(decimal_integer(std::numeric_limits<int>::max()));
  }
  suite->get_option("--seed")->transform(decimal_integer(std::numeric_limits<long long>::max()));
  for (CLI::Option* option :
       {compare_max_time_option, ik->get_option("--max-time-ms"), ik->get_option("--tolerance")}) {
    option->check(decimal_number);
  }

  // CLI11 calls a word that is no subcommand a missing one.
  if (argc > 1 && argv[1][0] != '-' &&
      app.get_subcommands([&](const CLI::App* sub) { return sub->get_name() == argv[1]; })
          .empty()) {
    std::cerr << "rcmik: unknown subcommand '" << argv[1] << "' (see rcmik --help)\n";
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rcmik: " << e.what() << " (see rcmik --help)\n";
    return kExitUsage;
  }

  if (track_points_option->count() > 0) track_args.points = track_points;
  if (compare_points_option->count() > 0) compare_args.points = compare_points;
  if (compare_max_time_option->count() > 0) compare_args.max_time_ms = compare_max_time_ms;
  compare_args.figures = !no_figures;

  try {
    if (*kinematics) RunKinematics(kin, std::cout);
    if (*track) std::cout << SummaryJson(RunTrack(track_args)).dump(2) << "\n";
    if (*compare) RunCompare(compare_args, std::cerr);
    if (*solvers) PrintSolvers(std::cout);
    if (*suite) rcmik::suite::RunSuite(suite_args, std::cerr);
    if (*ik) std::cout << IkSummaryJson(RunIk(ik_args)).dump(2) << "\n";
    // A result that did not reach stdout (a full disk, a closed pipe) is not a success.
    if (!(std::cout << std::flush)) {
      std::cerr << "rcmik: cannot write the output to stdout\n";
      return kExitUsage;
    }
    return kExitOk;
  } catch (const UsageError& e) {
    std::cerr << "rcmik: " << e.what() << "\n";
    return kExitUsage;
  } catch (const rcmik::InputError& e) {
    std::cerr << "rcmik: " << e.what() << "\n";
    return kExitInputFile;
  } catch (const std::exception& e) {
    std::cerr << "rcmik: internal error: " << e.what() << "\n";
    return kExitInternalError;
  }
}
