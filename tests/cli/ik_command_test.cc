// `rcmik ik` through the built binary (issue 15 item 2): the JSON summary and
// results.csv of a run, and every bad input with its exit code
// (cli/exit_codes.h) and a one-line message naming the flag, file and line.
#include "cli/ik_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/track_command.h"
#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/model.h"
#include "tests/support/require_solver.h"

namespace rcmik {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kOk = 0, kUsage = 2, kInputFile = 3;

const std::string kUrdf = std::string(RCMIK_DATA_DIR) + "/urdf/kc1.urdf";
const char* const kQ0 = "0,-0.17,0,1.31,0,1.57,0,0,0";

// A results.csv row's fields, and its q (KC-1's 9 joints, after the 9 columns before them).
std::vector<std::string> ResultFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream row(line);
  for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
  return fields;
}

VectorX ResultQ(const std::vector<std::string>& fields) {
  VectorX q(9);
  for (int k = 0; k < 9; ++k) q[k] = std::stod(fields.at(static_cast<std::size_t>(9 + k)));
  return q;
}

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

class IkCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rcmik_ik_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // Two reachable targets: the tip at q0 and at a second configuration.
    const Model model = Model::FromUrdfFile(kUrdf, "base_link", "link_ee");
    Data data(model);
    std::ostringstream csv;
    csv << "x,y,z,qw,qx,qy,qz\n" << std::setprecision(17);
    for (const VectorX& v :
         {VectorX((VectorX(9) << 0, -0.17, 0, 1.31, 0, 1.57, 0, 0, 0).finished()),
          VectorX((VectorX(9) << 0.3, 0.2, -0.1, 1.0, 0.2, 1.2, 0.1, 0.2, -0.1).finished())}) {
      ForwardKinematics(model, data, v);
      const Pose& X = data.X_BF[static_cast<std::size_t>(model.tip_frame())];
      const Eigen::Quaterniond r(X.linear());
      csv << X.translation().x() << ',' << X.translation().y() << ',' << X.translation().z() << ','
          << r.w() << ',' << r.x() << ',' << r.y() << ',' << r.z() << "\n";
    }
    targets_ = Write("targets.csv", csv.str());
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path file = dir_ / name;
    std::ofstream(file) << text;
    return file.string();
  }

  CliRun Rcmik(const std::string& arguments) const {
    const std::string out = (dir_ / "stdout").string(), err = (dir_ / "stderr").string();
    const int status =
        std::system((std::string(RCMIK_CLI) + " " + arguments + " >" + out + " 2>" + err).c_str());
    CliRun run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::stringstream o, e;
    o << std::ifstream(out).rdbuf();
    e << std::ifstream(err).rdbuf();
    run.out = o.str();
    run.err = e.str();
    return run;
  }

  std::string Ik(const std::string& extra, const std::string& targets = "") const {
    return "ik --urdf " + kUrdf + " --base base_link --tip link_ee --targets " +
           (targets.empty() ? targets_ : targets) + " " + extra;
  }

  static void ExpectError(const CliRun& run, int code, const std::string& needle) {
    EXPECT_EQ(run.exit_code, code) << run.err;
    EXPECT_THAT(run.err, HasSubstr(needle));
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line: " << run.err;
  }

  fs::path dir_;
  std::string targets_;
};

// Ceres logs through glog (its minimizer's LOG(ERROR) when an evaluation
// fails); the outcome is the status, and stderr stays empty. A prismatic
// joint_1 of range 1e200 had printed some 200 lines (a helper's sweep).
TEST_F(IkCommand, CeresDoesNotWriteToStderr) {
  RCMIK_REQUIRE_SOLVER("ceres");
  std::stringstream urdf;
  urdf << std::ifstream(kUrdf).rdbuf();
  std::string text = urdf.str();
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace(R"(<joint name="joint_1" type="revolute">)",
          R"(<joint name="joint_1" type="prismatic">)");
  replace(R"(lower="-12.566370614359172" upper="12.566370614359172")",
          R"(lower="-1e200" upper="1e200")");
  const std::string huge_range = Write("huge_range.urdf", text);
  // Targets the first solve misses, so that the restarts sample joint_1.
  const std::string targets = Write("far_targets.csv",
                                    "x,y,z,qw,qx,qy,qz\n0.468,-0.024,0.279,0.5,0.5,0.5,0.5\n"
                                    "0.47,-0.02,0.28,0.5,0.5,0.5,0.5\n");
  for (const char* solver : {"ceres", "ceres_restart"}) {
    const CliRun run =
        Rcmik("ik --urdf " + huge_range + " --base base_link --tip link_ee --targets " + targets +
              " --trocar 0.406,-0.024,0.415 --shaft-from interface_link "
              "--shaft-to pitch_link --solver " +
              solver + " --out " + (dir_ / solver).string());
    EXPECT_EQ(run.exit_code, kOk) << solver << ": " << run.err;
    EXPECT_EQ(run.err, "") << solver;
  }
}

TEST_F(IkCommand, SolvesEveryTargetAndWritesResults) {
  const std::string seeds =
      Write("seeds.csv", std::string("j1,j2,j3,j4,j5,j6,j7,p,y\n") + kQ0 + "\n" + kQ0 + "\n");
  // The default 5 ms budget holds on a release build; under ASan the solves
  // are several times slower, so the budget is raised: the test checks the
  // command's outputs, not its speed (bench/global_ik.sh measures that).
  const CliRun run =
      Rcmik(Ik("--max-time-ms 2000 --seeds " + seeds + " --out " + (dir_ / "out").string()));
  ASSERT_EQ(run.exit_code, kOk) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["solver"], cli::kDefaultIkSolver);
  EXPECT_EQ(j["targets"], 2);
  EXPECT_EQ(j["solved"], 2);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), 1.0);
  EXPECT_EQ(j["statuses"]["converged"].get<int>() + j["statuses"]["fallback"].get<int>(), 2);
  EXPECT_TRUE(j["statuses"].contains("time_budget"));
  for (const char* key : {"mean", "median", "p95", "max"}) EXPECT_TRUE(j["solve_us"].contains(key));
  EXPECT_TRUE(j["restarts"].contains("mean"));
  EXPECT_TRUE(j["restarts"].contains("max"));

  std::ifstream csv(dir_ / "out" / "results.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "index,status,solve_us,restarts,pose_error,rcm_error_m,manipulability,shaft_fraction,"
            "min_clearance_m,q_1,q_2,q_3,q_4,q_5,q_6,q_7,q_8,q_9");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 17) << line;
    EXPECT_NE(line.find(",,,"), std::string::npos)
        << "no shaft_fraction without --trocar, no clearance without a distance task: " << line;
  }
  EXPECT_EQ(rows, 2);
}

TEST_F(IkCommand, NominalSeedAndRcmWithAnotherSolver) {
  // The trocar at q0's shaft (0.1137 mm off, docs/chains.md) is met by the
  // first target's pose with the RCM as a constraint.
  const CliRun run =
      Rcmik(Ik("--solver hqp_restart --max-time-ms 50 --trocar 0.406,-0.024,0.415 "
               "--shaft-from interface_link --shaft-to pitch_link --out " +
               (dir_ / "out").string()));
  ASSERT_EQ(run.exit_code, kOk) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["solver"], "hqp_restart");
  EXPECT_EQ(j["targets"], 2);
  // shaft_fraction: where the trocar's closest point lies on the shaft,
  // (p_trocar - p_pre) . s / |p_post - p_pre| by forward kinematics of q.
  const Model model = Model::FromUrdfFile(kUrdf, "base_link", "link_ee");
  Data data(model);
  const Vector3 trocar(0.406, -0.024, 0.415);
  std::ifstream results(dir_ / "out" / "results.csv");
  std::string line;
  std::getline(results, line);
  while (std::getline(results, line)) {
    const std::vector<std::string> fields = ResultFields(line);
    ASSERT_EQ(fields.size(), 9u + 9u) << line;
    ForwardKinematics(model, data, ResultQ(fields));
    const Vector3 pre =
        data.X_BF[static_cast<std::size_t>(model.FrameIndex("interface_link"))].translation();
    const Vector3 post =
        data.X_BF[static_cast<std::size_t>(model.FrameIndex("pitch_link"))].translation();
    const double expected = (trocar - pre).dot(post - pre) / (post - pre).squaredNorm();
    EXPECT_NEAR(std::stod(fields[7]), expected, 1e-12) << line;
  }
}

TEST_F(IkCommand, BadFlags) {
  ExpectError(Rcmik(Ik("--max-time-ms 0")), kUsage, "--max-time-ms");
  ExpectError(Rcmik(Ik("--max-time-ms -3")), kUsage, "--max-time-ms");
  ExpectError(Rcmik(Ik("--max-time-ms abc")), kUsage, "--max-time-ms");
  ExpectError(Rcmik(Ik("--tolerance 0")), kUsage, "--tolerance");
  ExpectError(Rcmik(Ik("--solver nope")), kUsage, "--solver");
  ExpectError(Rcmik(Ik("--trocar 0.4,0,0.4")), kUsage, "--trocar needs --shaft-from");
  ExpectError(Rcmik(Ik("--shaft-from interface_link")), kUsage, "need --trocar");
  ExpectError(Rcmik(Ik("--trocar 0.4,0 --shaft-from interface_link --shaft-to pitch_link")), kUsage,
              "--trocar");
}

// --tasks / --constraints take a scenario file's `tasks:` / `constraints:`
// values: with [[position]] the tip reaches the targets' positions (by
// forward kinematics of results.csv's q) and leaves their rotations free,
// here the identity, which neither target has (pose errors above 0.1).
TEST_F(IkCommand, ATaskStackFromTheCommandLine) {
  const Model model = Model::FromUrdfFile(kUrdf, "base_link", "link_ee");
  Data data(model);
  std::vector<Vector3> positions;
  {
    std::ifstream in(targets_);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::stringstream fields(line);
      Vector3 p;
      char comma = 0;
      fields >> p.x() >> comma >> p.y() >> comma >> p.z();
      positions.push_back(p);
    }
  }
  ASSERT_EQ(positions.size(), 2u);
  std::ostringstream csv;
  csv << std::setprecision(17);
  for (const Vector3& p : positions) csv << p.x() << ',' << p.y() << ',' << p.z() << ",1,0,0,0\n";
  const std::string targets = Write("positions.csv", csv.str());
  const CliRun run = Rcmik(
      Ik("--solver hqp --max-time-ms 2000 --tasks '[[position]]' --out " + (dir_ / "out").string(),
         targets));
  ASSERT_EQ(run.exit_code, kOk) << run.err;
  std::ifstream results(dir_ / "out" / "results.csv");
  std::string line;
  std::getline(results, line);  // header: index,status,solve_us,restarts,pose_error,...
  for (const Vector3& target : positions) {
    ASSERT_TRUE(std::getline(results, line));
    const std::vector<std::string> fields = ResultFields(line);
    ASSERT_EQ(fields.size(), 9u + 9u) << line;
    EXPECT_EQ(fields[1], "converged") << line;
    EXPECT_GT(std::stod(fields[4]), 0.1) << "the rotation is not a task: " << line;
    ForwardKinematics(model, data, ResultQ(fields));
    const Pose& X = data.X_BF[static_cast<std::size_t>(model.tip_frame())];
    EXPECT_LT((X.translation() - target).norm(), 1e-5) << line;
  }

  ExpectError(Rcmik(Ik("--tasks '[[position], [bogus]]'")), kUsage,
              "--tasks: tasks[1][0]: unknown task type 'bogus'");
  ExpectError(Rcmik(Ik("--tasks '[[rcm], [position]]'")), kUsage,
              "--tasks: tasks[0][0]: rcm: no RCM is given");
  ExpectError(Rcmik(Ik("--tasks '[[position]'")), kUsage, "--tasks: YAML syntax error");
  const std::string plane =
      "'[{type: distance, frame: link_ee, plane: {point: [0, 0, 0], normal: "
      "[0, 0, 1]}}]'";
  ExpectError(Rcmik(Ik("--solver nsp --constraints " + plane)), kUsage,
              "--solver nsp: nsp: constraints[0] 'distance' is an inequality");
  ExpectError(Rcmik(Ik("--constraints '[{type: distance, frame: nowhere, plane: {point: [0, 0, "
                       "0], normal: [0, 0, 1]}}]'")),
              kUsage, "--constraints: constraints[0]: distance.frame: link 'nowhere'");
  ExpectError(Rcmik(Ik("--manipulability maybe")), kUsage, "--manipulability");
}

// With a distance constraint, results.csv's min_clearance_m is the tip's
// height over the plane z = 0.1 by forward kinematics of its q, and the
// summary gives the smallest and the targets inside it (track's keys).
TEST_F(IkCommand, AConstraintsClearanceIsReported) {
  const CliRun run =
      Rcmik(Ik("--solver hqp --max-time-ms 2000 --constraints '[{type: distance, "
               "frame: link_ee, plane: {point: [0, 0, 0.1], normal: [0, 0, 1]}}]' "
               "--out " +
               (dir_ / "out").string()));
  ASSERT_EQ(run.exit_code, kOk) << run.err;
  const Model model = Model::FromUrdfFile(kUrdf, "base_link", "link_ee");
  Data data(model);
  std::ifstream results(dir_ / "out" / "results.csv");
  std::string line;
  std::getline(results, line);
  double smallest = std::numeric_limits<double>::infinity();
  int rows = 0;
  while (std::getline(results, line)) {
    ++rows;
    const std::vector<std::string> fields = ResultFields(line);
    ASSERT_EQ(fields.size(), 9u + 9u) << line;
    ForwardKinematics(model, data, ResultQ(fields));
    const double height =
        data.X_BF[static_cast<std::size_t>(model.tip_frame())].translation().z() - 0.1;
    EXPECT_NEAR(std::stod(fields[8]), height, 1e-12) << line;
    smallest = std::min(smallest, height);
  }
  EXPECT_EQ(rows, 2);
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_NEAR(j["min_clearance_m"].get<double>(), smallest, 1e-12);
  EXPECT_EQ(j["clearance_violations"].get<int>(), smallest < -1e-5 ? 1 : 0);
}

// Shaft links whose origins coincide (a revolute joint about the origin
// between them) leave the RCM undefined for every target: refused before any
// solve (RcmGeometry::FromLinks, an input error naming the URDF), not a run of
// restarts that ends every target at the time budget.
TEST_F(IkCommand, CoincidentShaftLinks) {
  const std::string urdf = Write("coincident.urdf", R"(<robot name="coincident">
  <link name="base"/><link name="a"/><link name="b"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="0" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="0" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="tip"/>
    <origin xyz="0 0 0.2"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="0" velocity="1"/></joint>
</robot>)");
  ExpectError(Rcmik("ik --urdf " + urdf + " --base base --tip tip --targets " + targets_ +
                    " --trocar 0,0,0.4 --shaft-from a --shaft-to b"),
              kInputFile, "shaft links 'a' and 'b' have the same origin at every configuration");
}

// tests/data/insertion_shaft_vanishes.urdf: a prismatic joint between the
// shaft frames whose origin makes them coincide at 0: the nominal
// configuration (0.1) has a shaft, a seed at 0 has none, and no solver can take a step there (hqp,
// hqp3, wqp, nsp and ceres ended this target numerical_error with an infinite RCM error at
// f4d52ef): the seeds file is refused, naming its line.
TEST_F(IkCommand, ASeedWhereTheShaftVanishes) {
  const std::string urdf =
      std::string(RCMIK_DATA_DIR) + "/../tests/data/insertion_shaft_vanishes.urdf";
  const std::string one_target = Write("one.csv", "0.1,0,0.5,1,0,0,0\n");
  const std::string rcm = " --trocar 0,0,0.4 --shaft-from a --shaft-to b";
  const std::string at_zero = Write("zero.csv", "q1,insert,q3\n0,0,0\n");
  ExpectError(Rcmik("ik --urdf " + urdf + " --base base --tip tip --targets " + one_target +
                    " --seeds " + at_zero + rcm),
              kInputFile, "zero.csv:2: the shaft frames' origins coincide at this seed");
  const std::string inserted = Write("inserted.csv", "0,0.05,0\n");
  const CliRun run = Rcmik("ik --urdf " + urdf + " --base base --tip tip --targets " + one_target +
                           " --seeds " + inserted + rcm + " --solver hqp");
  EXPECT_EQ(run.exit_code, kOk) << run.err;
  // With seeds given, the midpoints are not used and not checked: a
  // symmetric insertion range, whose midpoint 0 closes the shaft, was refused.
  std::ifstream in(urdf);
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string from = "lower=\"0\" upper=\"0.2\"";
  text.replace(text.find(from), from.size(), "lower=\"-0.2\" upper=\"0.2\"");
  const std::string symmetric = Write("symmetric.urdf", text);
  const CliRun seeded = Rcmik("ik --urdf " + symmetric + " --base base --tip tip --targets " +
                              one_target + " --seeds " + inserted + rcm + " --solver hqp");
  EXPECT_EQ(seeded.exit_code, kOk) << seeded.err;
  ExpectError(Rcmik("ik --urdf " + symmetric + " --base base --tip tip --targets " + one_target +
                    rcm + " --solver hqp"),
              kUsage, "have coincident origins at the joint-range midpoints");
}

// track's geometry.csv leaves p_rcm and the shaft fraction empty at a point
// whose shaft frames coincide (the same URDF with insert = 0): the RCM is
// undefined there (it repeated the last defined point's values).
TEST(GeometryCsv, NoRcmWhereTheShaftFramesCoincide) {
  const Model model = Model::FromUrdfFile(
      std::string(RCMIK_DATA_DIR) + "/../tests/data/insertion_shaft_vanishes.urdf", "base", "tip");
  const RcmGeometry rcm = RcmGeometry::FromLinks(model, "a", "b", Vector3(0.0, 0.0, 0.4));
  const ScenarioInstance instance{Scenario{}, model, rcm, std::vector<Pose>(2, Pose::Identity())};
  TrackResult result;
  for (const double insert : {0.1, 0.0}) {
    PointRecord p;
    p.index = static_cast<int>(result.points.size());
    p.q = Vector3(0.0, insert, 0.0);
    p.trocar = rcm.p_trocar_B;
    result.points.push_back(p);
  }
  std::ostringstream out;
  cli::WriteGeometryCsv(instance, result, out);
  std::istringstream lines(out.str());
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::stringstream fields(line + ",");  // the trailing comma keeps a last empty cell
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 3u);
  for (const std::string column : {"rcm_x", "rcm_y", "rcm_z", "shaft_fraction"}) {
    const auto at = std::find(rows[0].begin(), rows[0].end(), column) - rows[0].begin();
    ASSERT_LT(at, static_cast<long>(rows[0].size())) << column;
    EXPECT_FALSE(rows[1][at].empty()) << column;
    EXPECT_TRUE(rows[2][at].empty()) << column << ": " << rows[2][at];
  }
  EXPECT_EQ(rows[2].size(), rows[0].size());
}

TEST_F(IkCommand, BadTargetsFile) {
  ExpectError(Rcmik(Ik("", (dir_ / "missing.csv").string())), kInputFile, "missing.csv");
  const std::string short_line = Write("short.csv", "x,y,z,qw,qx,qy,qz\n0.4,0,0.3,1,0,0,0\n1,2\n");
  ExpectError(Rcmik(Ik("", short_line)), kInputFile, "short.csv:3");
  const std::string word = Write("word.csv", "0.4,0,0.3,1,0,zero,0\n");
  ExpectError(Rcmik(Ik("", word)), kInputFile, "word.csv:1");
}

TEST_F(IkCommand, BadSeedsFile) {
  const std::string wrong_length = Write("len.csv", std::string(kQ0) + "\n0,0,0\n");
  ExpectError(Rcmik(Ik("--seeds " + wrong_length)), kInputFile, "len.csv:2: expected 9");
  const std::string outside = Write("out.csv", std::string(kQ0) + "\n0,3,0,0,0,0,0,0,0\n");
  ExpectError(Rcmik(Ik("--seeds " + outside)), kInputFile, "out.csv:2: column 2 (joint joint_2)");
  const std::string word = Write("word.csv", "q1,q2\n0,x,0,0,0,0,0,0,0\n" + std::string(kQ0));
  ExpectError(Rcmik(Ik("--seeds " + word)), kInputFile, "word.csv:2");
  const std::string count = Write("count.csv", std::string(kQ0) + "\n");
  ExpectError(Rcmik(Ik("--seeds " + count)), kInputFile, "1 seed lines for 2 targets");
}

}  // namespace
}  // namespace rcmik
