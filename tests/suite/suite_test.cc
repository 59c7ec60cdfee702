// `rcmik suite`: the suite file and its errors, the generated families (the
// first target at q0, the trocar on the shaft, targets through the trocar,
// the conflict), `seeding: common`, results identical for --jobs 1 and 2,
// a case rerun by `rcmik track` exactly, and failures that leave no suite.json.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/exit_codes.h"
#include "cli/track_command.h"
#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/rcm.h"
#include "rcmik/kinematics/se3.h"
#include "rcmik/problems/scenario.h"
#include "suite/scenario_generator.h"
#include "suite/suite_command.h"
#include "suite/suite_file.h"
#include "tests/support/require_solver.h"

namespace rcmik::suite {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using ::testing::HasSubstr;

const std::string kCiSuite = std::string(RCMIK_TESTS_DIR) + "/suite/ci_suite.yaml";

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rcmik_suite_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string WriteText(const std::string& file, const std::string& text) {
  std::ofstream(file) << text;
  return file;
}

// The CI suite's text with `from` replaced by `to`, written to dir/name.
std::string EditedSuite(const std::string& dir, const std::string& from, const std::string& to) {
  std::ifstream in(kCiSuite);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string urdf = std::string(RCMIK_TESTS_DIR) + "/../data/urdf/";
  for (std::size_t p; (p = text.find("../../data/urdf/")) != std::string::npos;) {
    text.replace(p, std::string("../../data/urdf/").size(), urdf);
  }
  return WriteText(dir + "/suite.yaml", text);
}

std::string LoadError(const std::string& file) {
  try {
    LoadSuiteFile(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

// suite.json without what may differ between runs: machine, run, solve times.
Json WithoutTimes(Json doc) {
  doc.erase("machine");
  doc.erase("run");
  for (Json& c : doc["cases"]) {
    for (Json& r : c["runs"]) r.erase("solve_us");
  }
  return doc;
}

std::vector<std::string> PointsWithoutTimes(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (fields.size() > 3) fields.erase(fields.begin() + 3);  // solve_us
    std::string joined;
    for (const std::string& f : fields) joined += f + ",";
    rows.push_back(joined);
  }
  return rows;
}

TEST(SuiteFile, DefaultSuiteHasSixRobotsFiveFamiliesTenCasesSevenSolvers) {
  const SuiteSpec spec = LoadSuiteFile(std::string(RCMIK_DATA_DIR) + "/suites/default.yaml");
  EXPECT_EQ(spec.robots.size(), 6u);
  EXPECT_EQ(spec.families.size(), 5u);
  EXPECT_EQ(spec.cases, 10);
  EXPECT_EQ(spec.solvers.size(), 7u);
  EXPECT_EQ(EnumerateCases(spec, spec.cases).size(), 300u);
}

TEST(SuiteFile, BadInputNamesFileAndKey) {
  const std::string dir = TempDir("bad");
  const std::string family =
      EditedSuite(dir, "cases: 2", "cases: 2\nfamilies: [rcm_helix, spiral]");
  EXPECT_THAT(LoadError(family), HasSubstr("suite.yaml: families[1]: unknown family 'spiral'"));
  const std::string key = EditedSuite(dir, "cases: 2", "casess: 2");
  EXPECT_THAT(LoadError(key), HasSubstr("suite.yaml: casess: unknown key"));
  const std::string zero = EditedSuite(dir, "cases: 2", "cases: 0");
  EXPECT_THAT(LoadError(zero), HasSubstr("suite.yaml: cases: must be between 1 and 100000"));
  // The scenario files' integers and numbers: one sign, decimal ("+-2"
  // had been read as -2; "+2" refused, though scenario files take it).
  const std::string signs = EditedSuite(dir, "cases: 2", "cases: +-2");
  EXPECT_THAT(LoadError(signs), HasSubstr("suite.yaml: cases: expected an integer, got '+-2'"));
  const std::string hex = EditedSuite(dir, "cases: 2", "cases: 0x2");
  EXPECT_THAT(LoadError(hex), HasSubstr("suite.yaml: cases: expected an integer, got '0x2'"));
  EXPECT_EQ(LoadSuiteFile(EditedSuite(dir, "cases: 2", "cases: +2")).cases, 2);
  const std::string link = EditedSuite(dir, "shaft_to: pitch_link\n", "shaft_to: no_link\n");
  EXPECT_THAT(LoadError(link), HasSubstr("suite.yaml: robots[0]:"));
  EXPECT_THAT(LoadError(link), HasSubstr("no_link"));
  const std::string start = EditedSuite(dir, "start: [0.0, -0.17,", "start: [0.0,");
  EXPECT_THAT(LoadError(start), HasSubstr("suite.yaml: robots[0]:"));
  // Outside the limits (joint_4 of KC-1: [-2.66, 2.66]); it was accepted, or
  // failed later naming a generated case's file.
  const std::string outside =
      EditedSuite(dir, "start: [0.0, -0.17, 0.0, 1.31,", "start: [0.0, -0.17, 0.0, 5.0,");
  EXPECT_THAT(
      LoadError(outside),
      HasSubstr("suite.yaml: robots[0]: start[3] (joint_4): 5 is outside the joint limits"));
  const std::string yaml = WriteText(dir + "/broken.yaml", "robots: [\n");
  EXPECT_THAT(LoadError(yaml), HasSubstr("broken.yaml: YAML syntax error"));
  EXPECT_THAT(LoadError(dir + "/missing.yaml"), HasSubstr("missing.yaml: suite file not found"));
  const std::string robots = WriteText(dir + "/norobots.yaml", "seed: 1\n");
  EXPECT_THAT(LoadError(robots), HasSubstr("norobots.yaml: robots: missing required key"));
}

TEST(Seeding, CommonAndPreviousAreParsedAndAnUnknownValueIsAnError) {
  const std::string dir = TempDir("seeding");
  std::ifstream in(std::string(RCMIK_DATA_DIR) + "/scenarios/kc1_helix_rcm.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string urdf = std::string(RCMIK_DATA_DIR) + "/urdf/kc1.urdf";
  text.replace(text.find("../urdf/kc1.urdf"), 16, urdf);
  EXPECT_EQ(LoadScenario(WriteText(dir + "/a.yaml", text)).seeding, SeedingMode::kPrevious);
  EXPECT_EQ(LoadScenario(WriteText(dir + "/b.yaml", text + "seeding: common\n")).seeding,
            SeedingMode::kCommon);
  EXPECT_EQ(LoadScenario(WriteText(dir + "/p.yaml", text + "seeding: predicted\n")).seeding,
            SeedingMode::kPredicted);
  try {
    LoadScenario(WriteText(dir + "/c.yaml", text + "seeding: random\n"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.yaml: seeding: unknown seeding 'random' (expected previous, "
                                    "common or predicted)"));
  }
}

// Each family's generated scenario: q0 reaches the first target (paths), the
// trocar is on the shaft at q0, random targets pass through the trocar, the
// conflict turns the orientation by 90-120 deg or moves the path out of reach.
TEST(Generator, FamiliesStartOnTheirPathWithTheTrocarOnTheShaft) {
  const SuiteSpec spec = LoadSuiteFile(kCiSuite);
  const std::string dir = TempDir("generator");
  for (const CaseSpec& c : EnumerateCases(spec, 2)) {
    SCOPED_TRACE(c.id);
    const GeneratedCase g = GenerateCase(spec, c);
    const GeneratedCase again = GenerateCase(spec, c);  // deterministic
    EXPECT_EQ(g.q0, again.q0);
    const std::string file = WriteCaseFiles(g, dir + "/" + c.id);
    const ScenarioInstance instance = InstantiateScenario(LoadScenario(file));
    EXPECT_EQ(instance.scenario.q0, g.q0);  // 17 digits: exact
    EXPECT_EQ(instance.rcm.has_value(), c.family != Family::kFreeLissajous);
    Data data(instance.model);
    RcmState state(instance.model);
    ForwardKinematics(instance.model, data, g.q0);
    const Pose tip = data.X_BF.back();
    if (instance.rcm) {
      ASSERT_TRUE(ComputeRcm(instance.model, data, *instance.rcm, state));
      EXPECT_LT(state.error, 1e-12);
      EXPECT_GT(state.shaft_fraction, 0.29);
      EXPECT_LT(state.shaft_fraction, 0.71);
    }
    const Pose& first = instance.path.front();
    const double angle = Eigen::AngleAxisd(tip.rotation().transpose() * first.rotation()).angle();
    switch (c.family) {
      case Family::kRcmHelix:
      case Family::kRcmLissajous:
      case Family::kFreeLissajous:
        EXPECT_LT((first.translation() - tip.translation()).norm(), 1e-12);
        EXPECT_LT(angle, 1e-9);
        EXPECT_EQ(instance.scenario.seeding, SeedingMode::kPrevious);
        break;
      case Family::kRcmRandomPoses:
        EXPECT_EQ(instance.scenario.seeding, SeedingMode::kCommon);
        EXPECT_EQ(instance.path.size(), 4u);
        break;
      case Family::kConflict:
        ASSERT_FALSE(g.variant.empty());
        if (g.variant == "orientation") {
          EXPECT_EQ(c.index % 2, 0);
          EXPECT_GT(angle, M_PI / 2 - 1e-9);
          EXPECT_LT(angle, 2 * M_PI / 3 + 1e-9);
        } else {
          EXPECT_GT((first.translation() - tip.translation()).norm(), 0.99);
        }
        break;
    }
  }
}

// The random targets are reachable with the shaft through the trocar: the
// generator's own projection guarantees it, checked here by the targets
// being met by some solver from q0 on most points.
TEST(Suite, JobsOneAndTwoGiveIdenticalResultsAndTrackRerunsACaseExactly) {
  const std::string one = TempDir("jobs1"), two = TempDir("jobs2");
  SuiteArguments args;
  args.suite = kCiSuite;
  args.figures = false;
  args.jobs = 1;
  args.out = one;
  std::ostringstream progress;
  const Json a = RunSuite(args, progress);
  args.jobs = 2;
  args.out = two;
  const Json b = RunSuite(args, progress);
  ASSERT_EQ(a["cases"].size(), 20u);
  EXPECT_EQ(WithoutTimes(a), WithoutTimes(b));
  EXPECT_THAT(progress.str(), HasSubstr("[20/20]"));
  EXPECT_TRUE(fs::exists(one + "/suite.md"));
  EXPECT_FALSE(fs::exists(one + "/suite.json.incomplete"));
  int random_converged = 0, random_points = 0;
  for (const Json& c : a["cases"]) {
    const std::string id = c["id"];
    for (const Json& run : c["runs"]) {
      const std::string sub =
          std::string(run["solver"]) + (run["manipulability"].get<bool>() ? "_on" : "_off");
      EXPECT_EQ(PointsWithoutTimes(one + "/cases/" + id + "/" + sub + "/points.csv"),
                PointsWithoutTimes(two + "/cases/" + id + "/" + sub + "/points.csv"))
          << id << " " << sub;
      if (c["family"] == "rcm_random_poses") {
        random_converged += run["converged"].get<int>();
        random_points += run["points"].get<int>();
      }
      if (c["family"] == "conflict") {
        EXPECT_EQ(run["converged"].get<int>(), 0) << id;
      }
    }
  }
  EXPECT_GT(random_converged, random_points / 2);
  // `rcmik track --scenario` on a written case gives the same points.
  const Json& c = a["cases"][0];
  cli::TrackArguments track;
  track.scenario = one + "/" + std::string(c["scenario"]);
  track.solver = "hqp";
  track.manipulability = "on";
  track.out = one + "/rerun";
  cli::RunTrack(track);
  EXPECT_EQ(PointsWithoutTimes(one + "/rerun/points.csv"),
            PointsWithoutTimes(one + "/cases/" + std::string(c["id"]) + "/hqp_on/points.csv"));
}

// A solver that cannot take a case's stack is listed per case and in
// suite.md, and the other solvers' runs go on (the run stopped at the
// first refusal, with no suite.json, before).
TEST(Suite, ARefusedSolverIsListedAndTheRunGoesOn) {
  RCMIK_REQUIRE_SOLVER("nlopt");
  const std::string out = TempDir("refusal");
  SuiteArguments args;
  args.suite = std::string(RCMIK_TESTS_DIR) + "/suite/refusal_suite.yaml";
  args.figures = false;
  args.jobs = 1;
  args.out = out;
  std::ostringstream progress;
  const Json suite = RunSuite(args, progress);
  ASSERT_EQ(suite["cases"].size(), 1u);
  const Json& c = suite["cases"][0];
  ASSERT_EQ(c["runs"].size(), 2u);
  for (const Json& run : c["runs"]) EXPECT_EQ(run["solver"], "hqp");
  ASSERT_TRUE(c.contains("refused"));
  ASSERT_EQ(c["refused"].size(), 2u);
  for (const Json& r : c["refused"]) {
    EXPECT_EQ(r["solver"], "nlopt");
    EXPECT_THAT(r["refused"].get<std::string>(), HasSubstr("6 joints"));
  }
  std::ifstream md(out + "/suite.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_THAT(text.str(),
              HasSubstr("- Refused at setup, not run (not in the tables): `nlopt` on `scara6`, 2 "
                        "run(s): nlopt: the chain has 6 joints"));
}

TEST(Suite, BadArgumentsAndAFailedCaseLeaveNoSuiteJson) {
  const std::string out = TempDir("fail");
  SuiteArguments args;
  args.suite = kCiSuite;
  args.figures = false;
  args.out = out;
  args.cases = 0;
  EXPECT_THROW(RunSuite(args, std::cerr), cli::UsageError);
  args.cases = 1;
  args.solvers = {"nosuch"};
  EXPECT_THROW(RunSuite(args, std::cerr), cli::UsageError);
  args.solvers = {"hqp"};
  // A stale suite.json from an earlier run, and a case directory that cannot be created.
  WriteText(out + "/suite.json", "{}");
  fs::create_directories(out + "/cases");
  WriteText(out + "/cases/kc1-rcm_lissajous-000", "not a directory");
  std::ostringstream progress;
  try {
    RunSuite(args, progress);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--out: cannot create"));
  }
  EXPECT_FALSE(fs::exists(out + "/suite.json"));
  EXPECT_FALSE(fs::exists(out + "/suite.json.incomplete"));
}

TEST(Suite, BinaryExitCodes) {
  const std::string cli = RCMIK_CLI;
  const std::string out = TempDir("binary");
  auto run = [&](const std::string& arguments) {
    const int status = std::system((cli + " suite " + arguments + " --no-figures --out " + out +
                                    " >/dev/null 2>" + out + "/err.txt")
                                       .c_str());
    return WEXITSTATUS(status);
  };
  EXPECT_EQ(run("--suite " + kCiSuite + " --cases 0"), cli::kExitUsage);
  // The file's bound (a huge --cases ended in std::bad_alloc, exit 1).
  EXPECT_EQ(run("--suite " + kCiSuite + " --cases 2000000000"), cli::kExitUsage);
  EXPECT_EQ(run("--suite " + kCiSuite + " --jobs 0"), cli::kExitUsage);
  EXPECT_EQ(run("--suite " + out + "/nothere.yaml"), cli::kExitInputFile);
  const std::string bad = EditedSuite(out, "cases: 2", "cases: 2\nfamilies: [spiral]");
  EXPECT_EQ(run("--suite " + bad), cli::kExitInputFile);
  std::ifstream in(out + "/err.txt");
  std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(message, HasSubstr("suite.yaml: families[0]: unknown family 'spiral'"));
  EXPECT_FALSE(fs::exists(out + "/suite.json"));
  // The file's solvers are the file's input (exit 2 before, the command line's code), and a
  // directory is named as one.
  EXPECT_EQ(
      run("--suite " + EditedSuite(out, "solvers: [hqp, nsp, ipopt]", "solvers: [hqp, nosuch]")),
      cli::kExitInputFile);
  std::ifstream solvers(out + "/err.txt");
  const std::string unknown((std::istreambuf_iterator<char>(solvers)),
                            std::istreambuf_iterator<char>());
  EXPECT_THAT(unknown, HasSubstr("suite.yaml: solvers: unknown solver 'nosuch'"));
  EXPECT_EQ(run("--suite " + out), cli::kExitInputFile);
  std::ifstream directory(out + "/err.txt");
  const std::string said((std::istreambuf_iterator<char>(directory)),
                         std::istreambuf_iterator<char>());
  EXPECT_THAT(said, HasSubstr("is a directory, not a suite file"));
}

}  // namespace
}  // namespace rcmik::suite
