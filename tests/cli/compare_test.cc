// `rcmik compare`: the files it writes, that results.md shows summary.json's
// numbers and labels the paper's as published, reproducibility, bad
// arguments, and one run through the built binary.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli/compare_command.h"
#include "cli/compare_report.h"
#include "cli/exit_codes.h"
#include "rcmik/kinematics/input_error.h"
#include "tests/support/data_files.h"
#include "tests/support/input_error_message.h"
#include "tests/support/require_solver.h"

namespace rcmik::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

std::string Scenario(const std::string& name) { return testing::ScenarioFile(name); }

std::string ReadFile(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh directory per test, removed afterwards.
class CompareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rcmik_compare_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A copy of data/scenarios/<name>.yaml as edited/<as>.yaml in the test's
  // directory, its URDF path made absolute and `from` replaced by `to`.
  std::string EditedScenario(const std::string& name, const std::string& as,
                             const std::string& from, const std::string& to) const {
    std::string text = ReadFile(Scenario(name));
    text.replace(text.find("urdf: ../urdf/"), 14,
                 "urdf: " + std::string(RCMIK_DATA_DIR) + "/urdf/");
    text.replace(text.find(from), from.size(), to);
    fs::create_directories(dir_ / "edited");
    const fs::path file = dir_ / "edited" / (as + ".yaml");
    std::ofstream(file) << text;
    return file.string();
  }

  // A reduced comparison: two paper scenarios (with and without the RCM),
  // two solvers, a few points, no figures.
  CompareArguments Reduced(const std::string& out) const {
    CompareArguments args;
    args.scenarios = {Scenario("kc1_helix_rcm"), Scenario("kc2_lissajous")};
    args.solvers = {"hqp", "wqp"};
    args.points = 4;
    args.out = (dir_ / out).string();
    args.figures = false;
    return args;
  }

  fs::path dir_;
};

// The cells of a Markdown table row ("| a | b |" -> {"a", "b"}).
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line.substr(1));
  std::string cell;
  while (std::getline(in, cell, '|')) {
    const std::size_t first = cell.find_first_not_of(' ');
    const std::size_t last = cell.find_last_not_of(' ');
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return cells;
}

// The Markdown table that follows `heading` in `text`: header cells, then rows.
std::vector<std::vector<std::string>> TableAfter(const std::string& text,
                                                 const std::string& heading) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text.substr(text.find(heading)));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) == 0) {
      if (line.rfind("|---", 0) != 0) rows.push_back(Cells(line));
    } else if (!rows.empty()) {
      break;
    }
  }
  return rows;
}

const Json& FindRun(const Json& summary, const std::string& scenario, const std::string& solver,
                    bool manipulability) {
  for (const Json& run : summary.at("runs")) {
    if (run.at("scenario") == scenario && run.at("solver") == solver &&
        run.at("manipulability") == manipulability) {
      return run;
    }
  }
  throw std::runtime_error("no run " + scenario + " " + solver);
}

// A number printed with 4 significant digits equals the JSON value.
void ExpectPrinted(const std::string& cell, double value, const std::string& where) {
  ASSERT_NE(cell, "-") << where;
  EXPECT_NEAR(std::stod(cell), value, 5e-4 * std::abs(value) + 1e-300) << where;
}

TEST_F(CompareTest, ReducedRunWritesEveryFile) {
  std::stringstream progress;
  const Json summary = RunCompare(Reduced("out"), progress);
  const fs::path out = dir_ / "out";
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "results.md"));
  EXPECT_EQ(Json::parse(ReadFile(out / "summary.json")), summary);
  ASSERT_EQ(summary.at("runs").size(), 8u);
  for (const char* key : {"host", "cpu", "cores", "os", "compiler", "build_type", "flags"}) {
    EXPECT_TRUE(summary.at("machine").contains(key)) << key;
  }
  for (const char* library : {"eigen", "ceres", "nlopt", "ipopt", "urdfdom", "yaml-cpp"}) {
    EXPECT_FALSE(summary.at("machine").at("libraries").at(library).get<std::string>().empty())
        << library;
  }
  for (const std::string scenario : {"kc1_helix_rcm", "kc2_lissajous"}) {
    for (const std::string run : {"hqp_off", "hqp_on", "wqp_off", "wqp_on"}) {
      const fs::path dir = out / scenario / run;
      const std::string points = ReadFile(dir / "points.csv");
      const std::string geometry = ReadFile(dir / "geometry.csv");
      EXPECT_EQ(std::count(points.begin(), points.end(), '\n'), 5) << dir;  // header + 4 points
      EXPECT_EQ(points.rfind("index,status,iterations,solve_us,manipulability,rcm_error_m,"
                             "pose_error,limit_violation,min_clearance_m,q_1,",
                             0),
                0u)
          << dir;
      EXPECT_EQ(std::count(geometry.begin(), geometry.end(), '\n'), 5) << dir;
      // Shaft ends only where there is an RCM.
      EXPECT_EQ(geometry.find("pre_x") != std::string::npos, scenario == "kc1_helix_rcm") << dir;
      if (scenario == "kc1_helix_rcm") {
        // The last column, the RCM point's place on the shaft: KC-1's trocar
        // is between the shaft's ends (docs/chains.md).
        std::istringstream lines(geometry);
        std::string line;
        std::getline(lines, line);
        EXPECT_EQ(line.substr(line.rfind(',') + 1), "shaft_fraction") << dir;
        while (std::getline(lines, line)) {
          const double fraction = std::stod(line.substr(line.rfind(',') + 1));
          EXPECT_GT(fraction, 0.0) << dir;
          EXPECT_LT(fraction, 1.0) << dir;
        }
      }
    }
  }
  EXPECT_THAT(progress.str(), HasSubstr("[1/8] kc1_helix_rcm hqp manip=off: "));
  EXPECT_THAT(progress.str(), HasSubstr("[8/8] kc2_lissajous wqp manip=on: "));
  EXPECT_THAT(ReadFile(out / "results.md"), HasSubstr("Figures were not drawn"));
}

TEST_F(CompareTest, TablesShowTheNumbersOfSummaryJson) {
  std::stringstream progress;
  const Json summary = RunCompare(Reduced("out"), progress);
  const std::string md = ReadFile(dir_ / "out" / "results.md");

  const struct {
    const char* heading;
    const char* scenario;
  } tables[] = {{"## Table II", "kc1_helix_rcm"}, {"## Table III", "kc2_lissajous"}};
  const std::map<std::string, std::pair<std::string, double>> metrics = {
      {"avg manipulability", {"avg_manipulability", 1.0}},
      {"max manipulability", {"max_manipulability", 1.0}},
      {"avg RCM error (mm)", {"avg_rcm_error_m", 1e3}},
      {"avg pose error", {"avg_pose_error", 1.0}}};
  for (const auto& table : tables) {
    const auto rows = TableAfter(md, table.heading);
    ASSERT_GE(rows.size(), 2u) << table.heading;
    const std::vector<std::string>& header = rows.front();
    int measured = 0;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::vector<std::string>& row = rows[r];
      if (row[1] == kPublishedLabel) continue;
      const std::string solver = row[1].substr(1, row[1].size() - 2);  // `hqp` -> hqp
      const auto& [key, scale] = metrics.at(row[0]);
      for (std::size_t c = 2; c < header.size(); ++c) {
        ASSERT_THAT(header[c], HasSubstr(table.scenario));
        const bool on = header[c].find("with opt.") != std::string::npos &&
                        header[c].find("without opt.") == std::string::npos;
        ExpectPrinted(row[c],
                      scale * FindRun(summary, table.scenario, solver, on).at(key).get<double>(),
                      row[0] + " " + solver + " " + header[c]);
        ++measured;
      }
    }
    EXPECT_EQ(measured, 2 * 2 * (table.scenario == std::string("kc1_helix_rcm") ? 4 : 3));
  }

  const auto runs = TableAfter(md, "## Per-point solve time");
  ASSERT_EQ(runs.size(), 1u + summary.at("runs").size());
  const std::vector<std::string> status_columns = {"converged", "fallback", "stalled",
                                                   "time_budget", "other failures"};
  EXPECT_EQ(std::vector<std::string>(runs[0].begin() + 3, runs[0].begin() + 8), status_columns);
  // Every status is counted in summary.json and explained in the text.
  for (const char* status : {"converged", "fallback", "stalled", "time_budget", "max_iterations",
                             "infeasible", "numerical_error"}) {
    for (const Json& run : summary.at("runs")) EXPECT_TRUE(run.at("statuses").contains(status));
    EXPECT_THAT(md, HasSubstr(std::string(status) + ": ")) << status;
  }
  for (std::size_t r = 1; r < runs.size(); ++r) {
    const std::vector<std::string>& row = runs[r];
    const Json& run = FindRun(summary, row[0].substr(1, row[0].size() - 2),
                              row[1].substr(1, row[1].size() - 2), row[2] == "on");
    EXPECT_EQ(row[3], std::to_string(run.at("converged").get<int>()) + "/" +
                          std::to_string(run.at("points").get<int>()));
    const Json& statuses = run.at("statuses");
    EXPECT_EQ(row[4], std::to_string(statuses.at("fallback").get<int>()));
    EXPECT_EQ(run.at("fallback"), statuses.at("fallback"));
    EXPECT_EQ(run.at("converged"), statuses.at("converged"));
    EXPECT_EQ(row[5], std::to_string(statuses.at("stalled").get<int>()));
    EXPECT_EQ(row[6], std::to_string(statuses.at("time_budget").get<int>()));
    EXPECT_EQ(row[7], std::to_string(statuses.at("max_iterations").get<int>() +
                                     statuses.at("infeasible").get<int>() +
                                     statuses.at("numerical_error").get<int>()));
    ExpectPrinted(row[8], run.at("solve_us").at("median"), "median");
    ExpectPrinted(row[9], run.at("solve_us").at("p95"), "p95");
    ExpectPrinted(row[10], run.at("solve_us").at("max"), "max");
    ExpectPrinted(row[11], run.at("solve_us").at("mean"), "mean");
    ExpectPrinted(row[12], run.at("avg_iterations"), "iterations");
    EXPECT_EQ(row[13], std::to_string(run.at("joint_limit_violations").get<int>()));
    EXPECT_EQ(row[14], std::to_string(run.at("limit_clamps").get<int>()));
    ExpectPrinted(row[15], run.at("min_manipulability"), "min m");
  }

  const auto change = TableAfter(md, "## Change of average manipulability");
  ASSERT_EQ(change.size(), 4u);  // header, published, hqp, wqp
  for (std::size_t r = 2; r < change.size(); ++r) {
    const std::string solver = change[r][0].substr(1, change[r][0].size() - 2);
    for (std::size_t c = 1; c < change[r].size(); ++c) {
      const std::string scenario = c == 1 ? "kc1_helix_rcm" : "kc2_lissajous";
      const double off = FindRun(summary, scenario, solver, false).at("avg_manipulability");
      const double on = FindRun(summary, scenario, solver, true).at("avg_manipulability");
      EXPECT_NEAR(std::stod(change[r][c]), 100.0 * (on / off - 1.0), 0.051) << change[r][c];
    }
  }
}

TEST_F(CompareTest, PublishedValuesAreLabelledAsPublished) {
  std::stringstream progress;
  RunCompare(Reduced("out"), progress);
  const std::string md = ReadFile(dir_ / "out" / "results.md");
  const PublishedTables published =
      LoadPublishedTables(std::string(RCMIK_DATA_DIR) + "/published/paper_tables.yaml");
  EXPECT_EQ(published.scenarios.size(), 4u);
  // Table II's published avg manipulability row: KC-1 without / with optimisation.
  const auto table = TableAfter(md, "## Table II");
  ASSERT_GE(table.size(), 2u);
  EXPECT_EQ(table[1][0], "avg manipulability");
  EXPECT_EQ(table[1][1], "published (paper), not measured here");
  EXPECT_EQ(std::stod(table[1][2]),
            *published.scenarios.at("kc1_helix_rcm").off.avg_manipulability);
  EXPECT_EQ(std::stod(table[1][3]), *published.scenarios.at("kc1_helix_rcm").on.avg_manipulability);
  EXPECT_DOUBLE_EQ(std::stod(table[1][2]), 0.270);  // the paper's Table II
  // The paper's +146 % (kc2_lissajous) sits in the published row of the change table.
  const auto change = TableAfter(md, "## Change of average manipulability");
  EXPECT_EQ(change[1][0], kPublishedLabel);
  EXPECT_EQ(change[1][2], "+146.0 %");
  const auto table3 = TableAfter(md, "## Table III");
  ASSERT_GE(table3.size(), 2u);
  EXPECT_EQ(table3[1][1], kPublishedLabel);
  EXPECT_EQ(table3[1][3], "0.824");  // the paper's Table III, KC-2 with optimisation
  // Each row is either the published one of its metric or a measured solver's.
  for (const auto* rows : {&table, &table3}) {
    int labelled = 0;
    for (std::size_t r = 1; r < rows->size(); ++r) {
      const std::string& source = (*rows)[r][1];
      labelled += source == kPublishedLabel ? 1 : 0;
      EXPECT_TRUE(source == kPublishedLabel || source == "`hqp`" || source == "`wqp`") << source;
    }
    EXPECT_EQ(labelled, rows == &table ? 4 : 3);
  }
  EXPECT_THAT(md, HasSubstr("except those labelled \"published (paper), not measured here\""));
}

// A per-point budget no point reaches (--max-time-ms), so that iteration
// budgets decide and nothing depends on the machine's speed or load.
constexpr double kNoTimeBudgetMs = 1e6;

// points.csv without its solve_us column.
std::string WithoutTimes(const std::string& csv) {
  std::stringstream in(csv), out;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string field;
    for (int column = 0; std::getline(fields, field, ','); ++column) {
      if (column != 3) out << field << ',';
    }
    out << '\n';
  }
  return out.str();
}

TEST_F(CompareTest, TwoRunsGiveIdenticalNumbersTimingsAside) {
  CompareArguments args;
  args.scenarios = {Scenario("kc1_helix_rcm"), Scenario("kc2_lissajous")};
  args.solvers = {"hqp", "wqp", "nsp"};
  args.points = 12;
  args.max_time_ms = kNoTimeBudgetMs;
  args.figures = false;
  std::stringstream progress;
  args.out = (dir_ / "a").string();
  Json first = RunCompare(args, progress);
  args.out = (dir_ / "b").string();
  Json second = RunCompare(args, progress);
  for (Json* summary : {&first, &second}) {
    for (Json& run : summary->at("runs")) {
      EXPECT_EQ(run.at("statuses").at("time_budget"), 0);
      run.erase("solve_us");
    }
  }
  EXPECT_EQ(first.at("runs"), second.at("runs"));
  for (const std::string scenario : {"kc1_helix_rcm", "kc2_lissajous"}) {
    for (const std::string run : {"nsp_off", "nsp_on", "hqp_on"}) {
      const fs::path a = dir_ / "a" / scenario / run, b = dir_ / "b" / scenario / run;
      EXPECT_EQ(WithoutTimes(ReadFile(a / "points.csv")), WithoutTimes(ReadFile(b / "points.csv")));
      EXPECT_EQ(ReadFile(a / "geometry.csv"), ReadFile(b / "geometry.csv"));
    }
  }
}

// A scenario whose start cannot be found (start: first_point, trocar out of
// reach) fails the comparison before the first run; it had run the scenarios
// before it, then written nothing.
TEST_F(CompareTest, AStartThatCannotBeFoundFailsBeforeAnyRun) {
  std::stringstream progress;
  CompareArguments args = Reduced("out");
  const std::string first_point =
      EditedScenario("kc1_helix_rcm", "kc1_far_trocar", "\nq0:", "\nstart: first_point\nq0:");
  std::string text = ReadFile(first_point);
  text.replace(text.find("trocar: [0.406, -0.024, 0.415]"), 30, "trocar: [3.0, 3.0, 3.0]");
  std::ofstream(first_point) << text;
  args.scenarios = {Scenario("kc2_lissajous"), first_point};
  EXPECT_THAT(InputErrorMessage([&] { RunCompare(args, progress); }),
              AllOf(HasSubstr("kc1_far_trocar.yaml: start: first_point"), HasSubstr("RCM error")));
  EXPECT_EQ(progress.str(), "");
}

// Composed solver names run as track and ik run them (they were refused:
// "unknown solver 'restart:hqp'").
TEST_F(CompareTest, ComposedSolverNamesAreTaken) {
  std::stringstream progress;
  CompareArguments args = Reduced("composed");
  args.scenarios = {Scenario("kc1_helix_rcm")};
  args.solvers = {"restart:hqp"};
  args.points = 2;
  const Json summary = RunCompare(args, progress);
  ASSERT_EQ(summary.at("runs").size(), 2u);
  EXPECT_EQ(summary.at("runs")[0].at("solver"), "restart:hqp");
  args.solvers = {"restart:nope"};
  EXPECT_THROW(RunCompare(args, progress), UsageError);
}

TEST_F(CompareTest, BadArgumentsAreRejectedBeforeAnyRun) {
  std::stringstream progress;
  CompareArguments args = Reduced("out");
  args.solvers = {"hqp", "nope"};
  try {
    RunCompare(args, progress);
    ADD_FAILURE() << "no error for an unknown solver";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--solvers: unknown solver 'nope' (registered: hqp"));
  }
  args = Reduced("out");
  args.solvers = {"hqp", "hqp"};
  EXPECT_THROW(RunCompare(args, progress), UsageError);
  args = Reduced("out");
  args.points = 0;
  try {
    RunCompare(args, progress);
    ADD_FAILURE() << "no error for --points 0";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--points: must be between 1 and 1000000 (got 0)"));
  }
  for (double bad : {0.0, -1.0, std::nan("")}) {
    args = Reduced("out");
    args.max_time_ms = bad;
    try {
      RunCompare(args, progress);
      ADD_FAILURE() << "no error for --max-time-ms " << bad;
    } catch (const UsageError& e) {
      EXPECT_THAT(e.what(), HasSubstr("--max-time-ms: must be finite and > 0"));
    }
  }
  // A name results.md's tables cannot show ('|' split the columns).
  const fs::path piped = dir_ / "a|b.yaml";
  fs::copy_file(Scenario("kc1_helix_rcm"), piped);
  args = Reduced("out");
  args.scenarios = {piped.string()};
  try {
    RunCompare(args, progress);
    ADD_FAILURE() << "no error for a scenario named a|b";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the scenario name 'a|b'"));
  }
  args = Reduced("out");
  args.scenarios.push_back((dir_ / "missing.yaml").string());
  try {
    RunCompare(args, progress);
    ADD_FAILURE() << "no error for a missing scenario";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing.yaml: scenario file not found"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));  // nothing ran
  EXPECT_EQ(progress.str(), "");
}

TEST_F(CompareTest, WithoutPythonItStillSucceedsAndSaysSo) {
  CompareArguments args = Reduced("out");
  args.figures = true;
  args.python = (dir_ / "no_python3").string();
  std::stringstream progress;
  RunCompare(args, progress);
  EXPECT_THAT(progress.str(), HasSubstr("warning: figures were not drawn"));
  const std::string md = ReadFile(dir_ / "out" / "results.md");
  EXPECT_THAT(md, HasSubstr("Figures were not drawn: " + args.python + " was not found"));
  EXPECT_THAT(md, Not(HasSubstr(".png")));
}

TEST_F(CompareTest, DefaultScenariosAreThePapersFourTheConflictAndTheStackScenarios) {
  std::vector<std::string> names;
  for (const std::string& file : DefaultScenarios()) names.push_back(fs::path(file).stem());
  EXPECT_EQ(names,
            (std::vector<std::string>{"kc1_helix_rcm", "kc2_helix_rcm", "kc1_lissajous",
                                      "kc2_lissajous", "kc1_conflict_rcm", "kc2_helix_tissue_plane",
                                      "kc1_helix_sphere", "kc2_helix_breathing"}));
  EXPECT_EQ(ConflictScenarioNames(), std::vector<std::string>{"kc1_conflict_rcm"});
  for (const std::string& name : ConflictScenarioNames()) EXPECT_TRUE(IsConflictScenario(name));
  EXPECT_EQ(StackScenarioNames(),
            (std::vector<std::string>{"kc2_helix_tissue_plane", "kc1_helix_sphere",
                                      "kc2_helix_breathing"}));
  for (const std::string& file : DefaultScenarios()) EXPECT_TRUE(fs::exists(file)) << file;
}

// A conflict is recognised by the path part of its name, for any chain.
TEST(CompareScenarioNames, ConflictByThePathPartOfTheName) {
  for (const char* name :
       {"kc1_conflict_rcm", "armA_conflict_rcm", "my_arm_conflict", "x_conflict"}) {
    EXPECT_TRUE(IsConflictScenario(name)) << name;
  }
  for (const char* name : {"kc1_helix_rcm", "conflict", "conflict_rcm", "kc1_conflicts_rcm",
                           "kc1_conflict_helix_rcm", "_rcm"}) {
    EXPECT_FALSE(IsConflictScenario(name)) << name;
  }
}

// The conflict scenario resampled: its own section with every solver and
// setting, the RCM and pose errors of summary.json, and a finding computed
// from them; it is not in Tables II/III.
TEST_F(CompareTest, ConflictSectionListsSolversAndErrorsOfTheRun) {
  CompareArguments args;
  args.scenarios = {Scenario("kc1_conflict_rcm")};
  args.solvers = {"hqp", "wqp"};
  args.points = 4;
  args.out = (dir_ / "out").string();
  args.figures = false;
  std::stringstream progress;
  const Json summary = RunCompare(args, progress);
  const std::string md = ReadFile(dir_ / "out" / "results.md");
  EXPECT_THAT(md, Not(HasSubstr("## Table II")));
  EXPECT_THAT(md, Not(HasSubstr("## Change of average manipulability")));
  ASSERT_THAT(md, HasSubstr("## Conflict: strict and weighted priorities"));
  const auto rows = TableAfter(md, "### `kc1_conflict_rcm`");
  ASSERT_EQ(rows.size(), 5u);  // header + hqp, wqp x off, on
  EXPECT_EQ(rows[0], (std::vector<std::string>{"solver", "manip. opt.", "points", "statuses",
                                               "avg RCM error (mm)", "max RCM error (mm)",
                                               "avg pose error", "max pose error"}));
  std::vector<std::string> listed;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string>& row = rows[r];
    const std::string solver = row[0].substr(1, row[0].size() - 2);
    listed.push_back(solver + "_" + row[1]);
    const Json& run = FindRun(summary, "kc1_conflict_rcm", solver, row[1] == "on");
    EXPECT_EQ(row[2], "4");
    EXPECT_EQ(run.at("converged"), 0) << solver;  // unconverged by design
    std::string statuses;  // every status with a point, in summary.json's order
    for (const auto& [status, count] : run.at("statuses").items()) {
      if (count.get<int>() == 0) continue;
      statuses += (statuses.empty() ? "" : ", ") + status + " " + std::to_string(count.get<int>());
    }
    EXPECT_EQ(row[3], statuses);
    EXPECT_THAT(row[3], Not(HasSubstr("converged")));
    ExpectPrinted(row[4], 1e3 * run.at("avg_rcm_error_m").get<double>(), "avg RCM " + solver);
    ExpectPrinted(row[5], 1e3 * run.at("max_rcm_error_m").get<double>(), "max RCM " + solver);
    ExpectPrinted(row[6], run.at("avg_pose_error"), "avg pose " + solver);
    ExpectPrinted(row[7], run.at("max_pose_error"), "max pose " + solver);
  }
  EXPECT_EQ(listed, (std::vector<std::string>{"hqp_off", "hqp_on", "wqp_off", "wqp_on"}));
  // The finding follows the numbers: hqp holds the RCM (1e-5 m), wqp does not.
  for (bool on : {false, true}) {
    EXPECT_LE(FindRun(summary, "kc1_conflict_rcm", "hqp", on).at("max_rcm_error_m"), 1e-5);
    EXPECT_GT(FindRun(summary, "kc1_conflict_rcm", "wqp", on).at("max_rcm_error_m"), 1e-5);
  }
  EXPECT_THAT(md, HasSubstr("Measured: 0 of 16 points converged over these runs. `hqp` (off and "
                            "on) kept the RCM error within rcm_error_max on every point"));
  EXPECT_THAT(md, HasSubstr("`wqp` (off and on) did not: RCM error up to "));
  // Not listed as ordinary failures.
  EXPECT_THAT(md, HasSubstr("`kc1_conflict_rcm`: a conflict scenario"));
  EXPECT_THAT(md, Not(HasSubstr("`hqp` on `kc1_conflict_rcm`, optimisation")));
}

const Json* FindRefusal(const Json& summary, const std::string& scenario, const std::string& solver,
                        bool manipulability) {
  for (const Json& entry : summary.at("refused")) {
    if (entry.at("scenario") == scenario && entry.at("solver") == solver &&
        entry.at("manipulability") == manipulability) {
      return &entry;
    }
  }
  return nullptr;
}

// The three stack scenarios resampled, with hqp (takes inequalities and the
// moving trocar) and nsp (refuses inequalities at setup): a section per
// family with summary.json's numbers, nsp listed as refused on the obstacle
// scenarios (not run, not a failure), and none of them in Tables II/III.
TEST_F(CompareTest, StackScenarioSectionsShowClearanceRcmAndRefusals) {
  CompareArguments args;
  for (const std::string& name : StackScenarioNames()) args.scenarios.push_back(Scenario(name));
  args.solvers = {"hqp", "nsp"};
  args.points = 6;
  // Cut by the clock mid-iteration, hqp may stop at a q the next steps would
  // bring back over the plane (measured: -0.9 mm under load); with
  // iterations deciding it keeps the constraint at every point.
  args.max_time_ms = kNoTimeBudgetMs;
  args.out = (dir_ / "out").string();
  args.figures = false;
  std::stringstream progress;
  const Json summary = RunCompare(args, progress);
  EXPECT_EQ(Json::parse(ReadFile(dir_ / "out" / "summary.json")), summary);
  EXPECT_EQ(summary.at("solvers"), Json({"hqp", "nsp"}));
  const std::string md = ReadFile(dir_ / "out" / "results.md");
  EXPECT_THAT(md, Not(HasSubstr("## Table II")));
  EXPECT_THAT(md, Not(HasSubstr("## Change of average manipulability")));

  // nsp refuses the two obstacle scenarios (both settings), runs the breathing one.
  ASSERT_EQ(summary.at("refused").size(), 4u);
  ASSERT_EQ(summary.at("runs").size(), 8u);  // 3 x hqp x 2 + breathing nsp x 2
  for (const std::string scenario : {"kc2_helix_tissue_plane", "kc1_helix_sphere"}) {
    for (bool on : {false, true}) {
      const Json* refusal = FindRefusal(summary, scenario, "nsp", on);
      ASSERT_NE(refusal, nullptr) << scenario;
      EXPECT_THAT(refusal->at("refused").get<std::string>(), HasSubstr("nsp: "));
      EXPECT_THAT(refusal->at("refused").get<std::string>(), HasSubstr("inequalit"));
      EXPECT_FALSE(fs::exists(dir_ / "out" / scenario / (on ? "nsp_on" : "nsp_off"))) << scenario;
    }
    EXPECT_THAT(progress.str(), HasSubstr(scenario + " nsp manip=off: refused: nsp: "));
  }
  EXPECT_EQ(FindRefusal(summary, "kc2_helix_breathing", "nsp", false), nullptr);

  ASSERT_THAT(md, HasSubstr("## Distance constraints"));
  ASSERT_THAT(md, HasSubstr("## Moving trocar"));
  for (const std::string scenario : {"kc2_helix_tissue_plane", "kc1_helix_sphere"}) {
    const auto rows = TableAfter(md, "### `" + scenario + "`");
    ASSERT_EQ(rows.size(), 5u) << scenario;  // header + hqp off, on + nsp refused off, on
    EXPECT_EQ(rows[0], (std::vector<std::string>{"solver", "manip. opt.", "points", "statuses",
                                                 "min clearance (mm)", "points violated",
                                                 "max RCM error (mm)", "avg pose error"}));
    for (std::size_t r = 1; r <= 2; ++r) {
      const std::vector<std::string>& row = rows[r];
      ASSERT_EQ(row[0], "`hqp`");
      const Json& run = FindRun(summary, scenario, "hqp", row[1] == "on");
      EXPECT_EQ(row[2], "6");
      ExpectPrinted(row[4], 1e3 * run.at("min_clearance_m").get<double>(), scenario + " clearance");
      EXPECT_EQ(row[5], std::to_string(run.at("clearance_violations").get<int>()));
      EXPECT_EQ(run.at("clearance_violations"), 0) << scenario;  // hqp keeps the constraint
      EXPECT_GE(run.at("min_clearance_m").get<double>(), -1e-5) << scenario;  // max_error
      ExpectPrinted(row[6], 1e3 * run.at("max_rcm_error_m").get<double>(), scenario + " RCM");
      ExpectPrinted(row[7], run.at("avg_pose_error"), scenario + " pose");
    }
    for (std::size_t r = 3; r <= 4; ++r) {
      EXPECT_EQ(rows[r][0], "`nsp`");
      EXPECT_EQ(rows[r][3], "refused: " + FindRefusal(summary, scenario, "nsp", rows[r][1] == "on")
                                              ->at("refused")
                                              .get<std::string>());
    }
  }
  // The plane blocks the first points of the helix: they cannot converge.
  EXPECT_LT(FindRun(summary, "kc2_helix_tissue_plane", "hqp", true).at("converged"), 6);
  EXPECT_THAT(md, HasSubstr("`hqp` (off and on) kept every constraint at every point"));
  EXPECT_THAT(md, HasSubstr("`nsp` (off and on) refused the scenario at setup (nsp: "));

  const auto rows = TableAfter(md, "### `kc2_helix_breathing`");
  ASSERT_EQ(rows.size(), 5u);  // header + hqp, nsp x off, on
  EXPECT_EQ(rows[0], (std::vector<std::string>{"solver", "manip. opt.", "points", "statuses",
                                               "avg RCM error (mm)", "max RCM error (mm)",
                                               "above rcm_error_max", "avg pose error"}));
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string>& row = rows[r];
    const std::string solver = row[0].substr(1, row[0].size() - 2);
    const Json& run = FindRun(summary, "kc2_helix_breathing", solver, row[1] == "on");
    ExpectPrinted(row[4], 1e3 * run.at("avg_rcm_error_m").get<double>(), "avg RCM " + solver);
    ExpectPrinted(row[5], 1e3 * run.at("max_rcm_error_m").get<double>(), "max RCM " + solver);
    EXPECT_EQ(row[6], std::to_string(run.at("rcm_violations").get<int>()));
    EXPECT_FALSE(run.contains("min_clearance_m"));
  }
  EXPECT_THAT(md, HasSubstr("Motion: trocar [0.406, -0.024, 0.415] m + [0, 0, 0.005] m sin(2 pi "
                            "i / 25) at path point i"));
  // The breathing points.csv has the trocar columns.
  EXPECT_THAT(ReadFile(dir_ / "out" / "kc2_helix_breathing" / "hqp_on" / "points.csv"),
              HasSubstr(",trocar_x,trocar_y,trocar_z,"));

  // The run table lists the refusals; "Measured here" does not count them as failures.
  EXPECT_THAT(md, HasSubstr("| `kc1_helix_sphere` | `nsp` | off | refused: nsp: "));
  EXPECT_THAT(md, HasSubstr("- Refused at setup (not run, not failures): `nsp` on "
                            "`kc2_helix_tissue_plane`, `nsp` on `kc1_helix_sphere`."));
  EXPECT_THAT(md, Not(HasSubstr("`hqp` on `kc2_helix_tissue_plane`, optimisation")));
}

TEST_F(CompareTest, GainsAreTheDefaultsAndTheirDeparturesFromTableIAreListed) {
  std::stringstream progress;
  RunCompare(Reduced("out"), progress);
  const std::string md = ReadFile(dir_ / "out" / "results.md");
  EXPECT_THAT(md, HasSubstr("docs/scenarios.md, \"Defaults\""));
  EXPECT_THAT(md, Not(HasSubstr("Tuned gains")));
  // rcmik/problems/settings.h against paper_tables.yaml, computed.
  EXPECT_THAT(md, HasSubstr("KC-1: K_w1 = 1e+04 (Table I: 1e-05), K_w2 = 1e+04 (Table I: 1e-05)"));
  // The paper files set no gains: no per-scenario gain line.
  EXPECT_THAT(md, Not(HasSubstr("the scenario file sets")));
  // A file that sets one is listed with the default and Table I.
  CompareArguments args = Reduced("out2");
  args.scenarios = {EditedScenario("kc2_lissajous", "kc2_lissajous",
                                   "solver:", "solver:\n  gains: {K_t3: 2.0e-6}")};
  args.solvers = {"hqp"};
  RunCompare(args, progress);
  EXPECT_THAT(ReadFile(dir_ / "out2" / "results.md"),
              HasSubstr("`kc2_lissajous`: the scenario file sets K_t3 = 2e-06 (default: 1e-06, "
                        "Table I: 1e-07)"));
}

// A run with none of the paper's scenarios claims no published values and
// lists no departures from Table I; one with KC-1 alone lists KC-1's only.
TEST_F(CompareTest, WithoutThePapersScenariosNoPublishedValuesAreClaimed) {
  std::stringstream progress;
  CompareArguments args = Reduced("robot");
  args.scenarios = {Scenario("panda_wrist_helix_rcm")};
  args.solvers = {"hqp"};
  RunCompare(args, progress);
  const std::string md = ReadFile(dir_ / "robot" / "results.md");
  EXPECT_THAT(md, Not(HasSubstr(kPublishedLabel)));
  EXPECT_THAT(md, Not(HasSubstr("the published row")));
  EXPECT_THAT(md, Not(HasSubstr("They depart from Table I")));
  EXPECT_THAT(md, HasSubstr("Every number below was measured by that command."));
  const auto change = TableAfter(md, "## Change of average manipulability");
  ASSERT_EQ(change.size(), 2u);  // the header and hqp's row
  EXPECT_EQ(change[1][0], "`hqp`");

  args.out = (dir_ / "kc1").string();
  args.scenarios = {Scenario("kc1_helix_rcm"), Scenario("panda_wrist_helix_rcm")};
  RunCompare(args, progress);
  const std::string kc1 = ReadFile(dir_ / "kc1" / "results.md");
  EXPECT_THAT(kc1, HasSubstr("They depart from Table I's mapping in KC-1: "));
  EXPECT_THAT(kc1, Not(HasSubstr("KC-2: ")));
  EXPECT_EQ(TableAfter(kc1, "## Change of average manipulability")[1][0], kPublishedLabel);
}

// `start: first_point` is stated for every file that sets it; the reason
// (start_note) only for the paper file whose reason was measured.
TEST_F(CompareTest, FirstPointStartAndItsReasonComeFromTheData) {
  std::stringstream progress;
  CompareArguments args = Reduced("own");
  args.scenarios = {
      EditedScenario("kc1_helix_rcm", "kc1_first_point", "\nq0:", "\nstart: first_point\nq0:"),
      Scenario("kc2_helix_rcm")};
  args.solvers = {"hqp"};
  RunCompare(args, progress);
  const std::string md = ReadFile(dir_ / "own" / "results.md");
  EXPECT_THAT(md, HasSubstr("- `kc1_first_point`: every solver starts from one common solve of the "
                            "first path point from q0 (`start: first_point`, by rcmik's "
                            "Levenberg-Marquardt IK, not timed).\n"));
  EXPECT_THAT(md, HasSubstr("- `kc2_helix_rcm`: every solver starts from one common solve of the "
                            "first path point from q0 (`start: first_point`, by rcmik's "
                            "Levenberg-Marquardt IK, not timed), not from q0 as in the paper: from "
                            "q0 the differential solvers stop in a local minimum"));
}

TEST_F(CompareTest, OrientationDepartureAndItsReasonComeFromTheData) {
  CompareArguments args = Reduced("out");
  args.scenarios = {Scenario("kc1_lissajous"), Scenario("kc2_lissajous")};
  args.solvers = {"hqp"};
  std::stringstream progress;
  RunCompare(args, progress);
  const std::string md = ReadFile(dir_ / "out" / "results.md");
  const PublishedTables published =
      LoadPublishedTables(std::string(RCMIK_DATA_DIR) + "/published/paper_tables.yaml");
  EXPECT_THAT(md, HasSubstr("`kc1_lissajous`: target orientation R_down = [[0, 0, 1], [1, 0, 0], "
                            "[0, 1, 0]] (rows) instead of the paper's stated R_d = R_up = "
                            "[[1, 0, 0], [0, 0, 1], [0, -1, 0]]: " +
                            published.scenarios.at("kc1_lissajous").orientation_note));
  EXPECT_FALSE(published.scenarios.at("kc1_lissajous").orientation_note.empty());
  EXPECT_THAT(md, Not(HasSubstr("`kc2_lissajous`: target orientation")));  // R_up, as stated
}

// tools/robustness_report.py on the summary.json of a short compare run: its
// tables carry summary.json's numbers; the test fails if the script fails.
TEST_F(CompareTest, RobustnessReportScript) {
  RCMIK_REQUIRE_SOLVER("ipopt");
  CompareArguments args;
  args.scenarios = {Scenario("ur5e_wrist_lissajous"), Scenario("kc1_conflict_rcm")};
  args.solvers = {"hqp", "ipopt"};
  args.points = 3;
  args.out = (dir_ / "out").string();
  args.figures = false;
  std::stringstream progress;
  const Json summary = RunCompare(args, progress);
  const fs::path doc = dir_ / "robustness.md";
  std::ofstream(doc) << "# Intro\n\nHand-written.\n\n<!-- Generated by tools/run_robustness.sh "
                        "(tools/robustness_report.py) below this line; do not edit. -->\n\nold\n";
  const std::string command = "/usr/bin/python3 " + std::string(RCMIK_TOOLS_DIR) +
                              "/robustness_report.py " + (dir_ / "out" / "summary.json").string() +
                              " --command 'rcmik compare x' --commit abc1234 --update " +
                              doc.string() + " >/dev/null 2>" + (dir_ / "err.txt").string();
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadFile(dir_ / "err.txt");
  const std::string md = ReadFile(doc);
  EXPECT_EQ(md.rfind("# Intro\n\nHand-written.\n\n<!-- Generated", 0), 0u);  // intro kept
  EXPECT_THAT(md, Not(HasSubstr("\nold\n")));
  EXPECT_THAT(md, HasSubstr("Command: `rcmik compare x` at commit abc1234."));
  EXPECT_THAT(md, HasSubstr("Machine: " + summary.at("machine").at("host").get<std::string>()));
  EXPECT_THAT(md, HasSubstr("one run on a shared"));
  const auto rows = TableAfter(md, "## Every run");
  ASSERT_EQ(rows.size(), 1u + summary.at("runs").size());
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string>& row = rows[r];
    const std::string scenario =
        row[0].substr(1, row[0].size() - 2) + "_" + row[1] + (row[2] == "yes" ? "_rcm" : "");
    const std::string solver = row[3].substr(1, row[3].size() - 2);
    const bool on = row[4] == "on";
    const Json& run = FindRun(summary, scenario, solver, on);
    EXPECT_EQ(row[5], std::to_string(run.at("converged").get<int>()) + "/3");
    EXPECT_THAT(row[6], Not(HasSubstr("converged")));
    ExpectPrinted(row[7], run.at("avg_manipulability"), "m");
    ExpectPrinted(
        row[8],
        run.at("avg_manipulability").get<double>() /
            FindRun(summary, scenario, "ipopt", on).at("avg_manipulability").get<double>(),
        "m / ipopt");
    ExpectPrinted(row[9], run.at("solve_us").at("median"), "median");
  }
  const auto conflict = TableAfter(md, "## Conflict: `kc1_conflict_rcm`");
  ASSERT_EQ(conflict.size(), 5u);
  for (std::size_t r = 1; r < conflict.size(); ++r) {
    const std::vector<std::string>& row = conflict[r];
    const Json& run =
        FindRun(summary, "kc1_conflict_rcm", row[0].substr(1, row[0].size() - 2), row[1] == "on");
    ExpectPrinted(row[4], 1e3 * run.at("avg_rcm_error_m").get<double>(), "avg RCM");
    ExpectPrinted(row[5], 1e3 * run.at("max_rcm_error_m").get<double>(), "max RCM");
    ExpectPrinted(row[6], run.at("avg_pose_error"), "avg pose");
    ExpectPrinted(row[7], run.at("max_pose_error"), "max pose");
  }
  // A bad input makes it fail.
  EXPECT_NE(
      std::system(("/usr/bin/python3 " + std::string(RCMIK_TOOLS_DIR) + "/robustness_report.py " +
                   (dir_ / "missing.json").string() + " >/dev/null 2>&1")
                      .c_str()),
      0);
}

// ---- The binary ----

struct ProcessRun {
  int exit_code;
  std::string err;
};

ProcessRun Rcmik(const fs::path& dir, const std::string& arguments) {
  const fs::path err = dir / "stderr.txt";
  const int status = std::system(
      (std::string(RCMIK_CLI) + " " + arguments + " >/dev/null 2>'" + err.string() + "'").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(err)};
}

TEST_F(CompareTest, BinaryWritesResultsWithFigures) {
  const fs::path out = dir_ / "out";
  const ProcessRun run = Rcmik(dir_, "compare --scenarios " + Scenario("kc1_helix_rcm") +
                                         " --solvers hqp --points 3 --out " + out.string());
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_THAT(run.err, HasSubstr("[2/2] kc1_helix_rcm hqp manip=on: "));
  const std::string md = ReadFile(out / "results.md");
  const bool matplotlib = std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0;
  if (matplotlib) {
    for (const char* png : {"manipulability_kc1_helix_rcm.png", "average_manipulability.png",
                            "solve_times.png", "path_3d_kc1_helix_rcm.png"}) {
      EXPECT_TRUE(fs::exists(out / "figures" / png)) << png;
      EXPECT_THAT(md, HasSubstr(std::string("](figures/") + png + ")"));
    }
  } else {
    EXPECT_THAT(run.err, HasSubstr("warning: figures were not drawn"));
    EXPECT_THAT(md, HasSubstr("Figures were not drawn"));
  }
}

// The family figures: clearance per point for an obstacle scenario, the
// trocar motion and RCM error for a breathing one, embedded in their sections.
TEST_F(CompareTest, StackScenarioFigures) {
  CompareArguments args;
  args.scenarios = {Scenario("kc1_helix_sphere"), Scenario("kc2_helix_breathing")};
  args.solvers = {"hqp", "nsp"};
  args.points = 4;
  args.out = (dir_ / "out").string();
  std::stringstream progress;
  RunCompare(args, progress);
  const std::string md = ReadFile(dir_ / "out" / "results.md");
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0) {
    EXPECT_THAT(md, HasSubstr("Figures were not drawn"));
    return;
  }
  for (const std::string png :
       {"clearance_kc1_helix_sphere.png", "breathing_kc2_helix_breathing.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / "out" / "figures" / png)) << png;
    EXPECT_THAT(md, HasSubstr("](figures/" + png + ")"));
  }
  EXPECT_LT(md.find("](figures/clearance_kc1_helix_sphere.png)"), md.find("## Moving trocar"));
  EXPECT_GT(md.find("](figures/breathing_kc2_helix_breathing.png)"), md.find("## Moving trocar"));
  EXPECT_THAT(md, Not(HasSubstr("manipulability_kc1_helix_sphere.png")));
}

// Every run refused (nsp takes no distance constraint): nothing to draw, and
// results.md says why; the figure script was run and died on zero panels.
TEST_F(CompareTest, WithEveryRunRefusedNoFigureIsDrawn) {
  CompareArguments args;
  args.scenarios = {Scenario("kc1_helix_sphere")};
  args.solvers = {"nsp"};
  args.points = 3;
  args.out = (dir_ / "out").string();
  std::stringstream progress;
  const Json summary = RunCompare(args, progress);
  EXPECT_TRUE(summary.at("runs").empty());
  EXPECT_EQ(summary.at("refused").size(), 2u);
  EXPECT_THAT(progress.str(), HasSubstr("no figures: every run was refused"));
  EXPECT_THAT(progress.str(), Not(HasSubstr("plot_results.py failed")));
  EXPECT_THAT(ReadFile(dir_ / "out" / "results.md"),
              HasSubstr("Figures were not drawn: every run was refused: nothing was measured."));
}

TEST_F(CompareTest, BinaryExitCodesForBadArguments) {
  const std::string scenario = " --scenarios " + Scenario("kc1_helix_rcm");
  const std::string out = " --out " + (dir_ / "out").string();
  ProcessRun run = Rcmik(dir_, "compare --solvers nope" + scenario + out);
  EXPECT_EQ(run.exit_code, kExitUsage);
  EXPECT_THAT(run.err, HasSubstr("rcmik: --solvers: unknown solver 'nope'"));
  run = Rcmik(dir_, "compare --points 0" + scenario + out);
  EXPECT_EQ(run.exit_code, kExitUsage);
  EXPECT_THAT(run.err, HasSubstr("rcmik: --points: must be between 1 and 1000000 (got 0)"));
  // The file's bound: a huge --points ended in std::bad_alloc (exit 1).
  run = Rcmik(dir_, "compare --points 2000000000" + scenario + out);
  EXPECT_EQ(run.exit_code, kExitUsage);
  EXPECT_THAT(run.err,
              HasSubstr("rcmik: --points: must be between 1 and 1000000 (got 2000000000)"));
  run = Rcmik(dir_, "compare --max-time-ms 0" + scenario + out);
  EXPECT_EQ(run.exit_code, kExitUsage);
  EXPECT_THAT(run.err, HasSubstr("rcmik: --max-time-ms: must be finite and > 0 (got 0)"));
  run = Rcmik(dir_, "compare --scenarios " + (dir_ / "missing.yaml").string() + out);
  EXPECT_EQ(run.exit_code, kExitInputFile);
  EXPECT_THAT(run.err, HasSubstr("missing.yaml: scenario file not found"));
  run = Rcmik(dir_, "compare --points" + scenario + out);
  EXPECT_EQ(run.exit_code, kExitUsage);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
}  // namespace rcmik::cli
