// Bad input through the command line (issue 6, part 1): the rcmik binary is
// run as a user would run it; each case checks the documented exit code
// (cli/exit_codes.h, README "Exit codes") and that the one-line message on
// stderr names the file, option, key, joint or link.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/hardening/hardening_support.h"

namespace rcmik {
namespace {

using ::testing::AllOf;
using testing::DataFile;
using ::testing::HasSubstr;
using testing::ScenarioText;
using testing::TempDir;

// cli/exit_codes.h
constexpr int kOk = 0, kUsage = 2, kInputFile = 3;

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs `rcmik <arguments>` (arguments are shell words, quoted by the caller).
CliRun Rcmik(const TempDir& dir, const std::string& arguments) {
  const std::string out = (dir.path() / "stdout").string();
  const std::string err = (dir.path() / "stderr").string();
  const std::string command = std::string(RCMIK_CLI) + " " + arguments + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream o, e;
  o << std::ifstream(out).rdbuf();
  e << std::ifstream(err).rdbuf();
  run.out = o.str();
  run.err = e.str();
  return run;
}

std::string Kinematics(const std::string& urdf, const std::string& tip = "link_ee",
                       const std::string& q = "0,-0.17,0,1.31,0,1.57,0,0,0") {
  return "kinematics --urdf '" + urdf + "' --base base_link --tip " + tip + " --q " + q;
}

void ExpectError(const CliRun& run, int exit_code, const std::string& needle) {
  EXPECT_EQ(run.exit_code, exit_code) << run.err;
  EXPECT_THAT(run.err, HasSubstr(needle));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line: " << run.err;
}

// ---- URDF through `rcmik kinematics` ----

TEST(CliUrdfTest, MissingFile) {
  const TempDir dir;
  const std::string urdf = (dir.path() / "missing.urdf").string();
  ExpectError(Rcmik(dir, Kinematics(urdf)), kInputFile, urdf + ": cannot open URDF file");
}

TEST(CliUrdfTest, NotXml) {
  const TempDir dir;
  const std::string urdf = dir.Write("robot.urdf", "joint_1: revolute\n");
  ExpectError(Rcmik(dir, Kinematics(urdf)), kInputFile, urdf + ": not a valid URDF");
}

TEST(CliUrdfTest, NoSuchLink) {
  const TempDir dir;
  ExpectError(Rcmik(dir, Kinematics(DataFile("urdf/kc1.urdf"), "link_eee")), kInputFile,
              "no link named 'link_eee'");
}

TEST(CliUrdfTest, TipNotBelowBase) {
  const TempDir dir;
  ExpectError(Rcmik(dir, "kinematics --urdf " + DataFile("urdf/kc1.urdf") +
                             " --base link_ee --tip base_link --q 0"),
              kInputFile, "link 'base_link' is not below link 'link_ee'");
}

TEST(CliUrdfTest, NoMovableJoint) {
  const TempDir dir;
  ExpectError(Rcmik(dir, "kinematics --urdf " + DataFile("urdf/test_mixed.urdf") +
                             " --base world --tip mount --q 0"),
              kInputFile, "'world' -> 'mount' has no movable joint");
}

// One joint of kc1.urdf edited: each message names the joint.
class CliBadJointTest : public ::testing::Test {
 protected:
  std::string EditedKc1(const std::string& from, const std::string& to) {
    std::stringstream text;
    text << std::ifstream(DataFile("urdf/kc1.urdf")).rdbuf();
    std::string urdf = text.str();
    const std::size_t at = urdf.find(from);
    EXPECT_NE(at, std::string::npos) << "test bug: " << from;
    if (at != std::string::npos) urdf.replace(at, from.size(), to);
    return dir_.Write("kc1_edited.urdf", urdf);
  }
  TempDir dir_;
};

TEST_F(CliBadJointTest, ZeroAxis) {
  const std::string urdf = EditedKc1("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>");
  ExpectError(Rcmik(dir_, Kinematics(urdf)), kInputFile, ": joint 'joint_1': <axis> is zero");
}

TEST_F(CliBadJointTest, NonFiniteAxis) {
  const std::string urdf = EditedKc1("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1e999\"/>");
  ExpectError(Rcmik(dir_, Kinematics(urdf)), kInputFile, urdf + ": ");
}

TEST_F(CliBadJointTest, LowerLimitAboveUpper) {
  const std::string urdf =
      EditedKc1("lower=\"-2.41\" upper=\"2.41\"", "lower=\"2.41\" upper=\"-2.41\"");
  ExpectError(Rcmik(dir_, Kinematics(urdf)), kInputFile,
              ": <limit> lower (2.4100000000000001) is above upper (-2.4100000000000001)");
}

TEST_F(CliBadJointTest, NonFiniteOrigin) {
  const std::string urdf = EditedKc1("<origin xyz=\"0 0 0.15643\"", "<origin xyz=\"0 0 1e999\"");
  ExpectError(Rcmik(dir_, Kinematics(urdf)), kInputFile, urdf + ": ");
}

// ---- Values on the command line ----

TEST(CliValueTest, WrongNumberOfJointValues) {
  const TempDir dir;
  ExpectError(Rcmik(dir, Kinematics(DataFile("urdf/kc1.urdf"), "link_ee", "0,0,0")), kUsage, "--q");
}

TEST(CliValueTest, NonFiniteJointValue) {
  const TempDir dir;
  ExpectError(Rcmik(dir, Kinematics(DataFile("urdf/kc1.urdf"), "link_ee", "0,nan,0,0,0,0,0,0,0")),
              kUsage, "--q");
}

TEST(CliValueTest, NonFiniteTrocar) {
  const TempDir dir;
  ExpectError(Rcmik(dir, Kinematics(DataFile("urdf/kc1.urdf")) +
                             " --trocar 0.4,inf,0.4 --shaft-from interface_link "
                             "--shaft-to pitch_link"),
              kUsage, "--trocar");
}

// ---- RCM links through `rcmik kinematics` ----

std::string KinematicsRcm(const std::string& from, const std::string& to) {
  return Kinematics(DataFile("urdf/kc1.urdf")) + " --trocar 0.406,-0.024,0.415 --shaft-from " +
         from + " --shaft-to " + to;
}

TEST(CliRcmTest, ShaftLinkNotOnTheChain) {
  const TempDir dir;
  ExpectError(Rcmik(dir, KinematicsRcm("interface_link", "grasp_link")), kInputFile,
              "link 'grasp_link' is not on the chain");
}

TEST(CliRcmTest, ShaftLinksInTheWrongOrder) {
  const TempDir dir;
  ExpectError(Rcmik(dir, KinematicsRcm("pitch_link", "interface_link")), kInputFile,
              "shaft link 'interface_link' must come after shaft link 'pitch_link'");
}

TEST(CliRcmTest, SameShaftLinkTwice) {
  const TempDir dir;
  ExpectError(Rcmik(dir, KinematicsRcm("pitch_link", "pitch_link")), kInputFile,
              "shaft link 'pitch_link' must come after shaft link 'pitch_link'");
}

TEST(CliRcmTest, CoincidentShaftFrames) {
  const TempDir dir;
  const std::string urdf = dir.Write("coincident.urdf", testing::CoincidentShaftUrdf());
  ExpectError(Rcmik(dir, "kinematics --urdf " + urdf +
                             " --base base --tip tip --q 0,0,0,0,0,0,0,0 --trocar 0,0,0.35 "
                             "--shaft-from shaft_a --shaft-to shaft_b"),
              kInputFile,
              "shaft links 'shaft_a' and 'shaft_b' have the same origin at every configuration");
}

// ---- Scenario files through `rcmik track` ----

std::string Track(const std::string& scenario, const std::string& solver = "hqp") {
  return "track --scenario '" + scenario + "' --solver " + solver + " --points 3";
}

TEST(CliScenarioTest, MissingFile) {
  const TempDir dir;
  const std::string file = (dir.path() / "nothere.yaml").string();
  ExpectError(Rcmik(dir, Track(file)), kInputFile, file + ": scenario file not found");
}

// A solver that cannot take the scenario's stack (nsp and a distance
// constraint): the message names the file (it began with "nsp: ").
TEST(CliScenarioTest, ASolverThatRefusesTheStackNamesTheFile) {
  const TempDir dir;
  const std::string file = DataFile("scenarios/kc2_helix_tissue_plane.yaml");
  ExpectError(Rcmik(dir, Track(file, "nsp")), kInputFile,
              file + ": nsp: constraints[0] 'distance' is an inequality");
}

// One edit of kc1_helix_rcm.yaml and the message after "<file>: ".
struct ScenarioCase {
  const char* name;
  std::string from, to, message;
};

class CliScenarioErrorTest : public ::testing::TestWithParam<ScenarioCase> {};

TEST_P(CliScenarioErrorTest, ExitsWithTheInputFileCodeNamingTheKey) {
  const TempDir dir;
  const std::string file =
      dir.Write("case.yaml", ScenarioText("kc1_helix_rcm", {{GetParam().from, GetParam().to}}));
  ExpectError(Rcmik(dir, Track(file)), kInputFile, file + ": " + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliScenarioErrorTest,
    ::testing::Values(
        ScenarioCase{"UnknownKey", "q0:", "colour: red\nq0:", "colour: unknown key"},
        ScenarioCase{"MistypedKey",
                     "  max_time_ms:", "  max_time:", "solver.max_time: unknown key"},
        ScenarioCase{"MissingKey", "  tip: link_ee\n", "", "chain.tip: missing required key"},
        ScenarioCase{"WrongType", "radius: 0.035", "radius: [0.035]",
                     "path.radius: expected a number, got a list"},
        ScenarioCase{"NonFiniteNumber", "max_time_ms: 10.0", "max_time_ms: .nan",
                     "solver.max_time_ms: expected a finite number, got '.nan'"},
        ScenarioCase{"OnePointPath", "points: 100", "points: 1",
                     "path.points: must be between 2 and 1000000 (got 1)"},
        ScenarioCase{"NotARotation", "[[0, 0, 1], [1, 0, 0], [0, 1, 0]]",
                     "[[0, 0, 1], [1, 0, 0], [0, 1, 1.0e-5]]",
                     "path.orientation: is not a rotation matrix"},
        ScenarioCase{"UnknownPathType", "type: helix", "type: spiral",
                     "path.type: unknown path type 'spiral'"},
        ScenarioCase{"Q0WrongSize", "q0: [0.0, -0.17, 0.0,", "q0: [-0.17, 0.0,",
                     "q0: expected 9 values"},
        ScenarioCase{"Q0OutsideLimits", "q0: [0.0, -0.17,", "q0: [0.0, -2.5,",
                     "q0[1] (joint_2): -2.5 is outside the joint limits"},
        ScenarioCase{"ShaftWrongOrder", "shaft_to: pitch_link", "shaft_to: base_link",
                     "rcm.shaft_to: link 'base_link' must come after rcm.shaft_from"},
        ScenarioCase{"ShaftNotOnChain", "shaft_to: pitch_link", "shaft_to: nowhere_link",
                     "rcm.shaft_to: link 'nowhere_link' is not on the chain"},
        ScenarioCase{"UrdfMissing", "kc1.urdf", "kc0.urdf", "chain.urdf: cannot open URDF file"}),
    [](const ::testing::TestParamInfo<ScenarioCase>& p) { return p.param.name; });

TEST(CliScenarioTest, UnknownSolverName) {
  const TempDir dir;
  ExpectError(Rcmik(dir, Track(DataFile("scenarios/kc1_helix_rcm.yaml"), "hqp_typo")), kUsage,
              "--solver: ");
}

// An option given without its value: CLI11 took the next option as the
// value ("--solvers" read as a scenario file).
TEST(CliScenarioTest, AnOptionWithoutItsValueIsNamed) {
  const TempDir dir;
  ExpectError(Rcmik(dir, "compare --scenarios --solvers hqp --out " + (dir.path() / "c").string()),
              kUsage, "--scenarios: expected a value, got the option --solvers");
  ExpectError(Rcmik(dir, "track --scenario --solver hqp"), kUsage,
              "--scenario: expected a value, got the option --solver");
  ExpectError(Rcmik(dir, "suite --solvers --cases 1"), kUsage,
              "--solvers: expected a value, got the option --cases");
  // An empty value had been read as the option left out (the scenario's
  // manipulability, the paper's stack; a helper's sweep).
  const std::string scenario = std::string(RCMIK_DATA_DIR) + "/scenarios/kc1_helix_rcm.yaml";
  ExpectError(Rcmik(dir, "track --scenario " + scenario + " --solver hqp --manipulability ''"),
              kUsage, "--manipulability: must not be empty");
  ExpectError(Rcmik(dir, "track --scenario " + scenario + " --solver hqp --points ''"), kUsage,
              "--points: must not be empty");
  ExpectError(Rcmik(dir, "ik --urdf x --base a --tip b --targets t --tasks ''"), kUsage,
              "--tasks: must not be empty");
}

TEST(CliScenarioTest, AnUnknownSubcommandIsNamed) {
  const TempDir dir;
  ExpectError(Rcmik(dir, "frob"), kUsage, "unknown subcommand 'frob'");
}

// Output that cannot be written is not a success: stdout on a full device
// (exit 0, the summary lost) and an empty --out (nothing written, silently).
TEST(CliScenarioTest, OutputThatCannotBeWrittenIsAnError) {
  const TempDir dir;
  const std::string track = Track(DataFile("scenarios/kc1_helix_rcm.yaml"));
  if (std::filesystem::exists("/dev/full")) {
    const int status = std::system(
        (std::string(RCMIK_CLI) + " " + track + " >/dev/full 2>" + (dir.path() / "err").string())
            .c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == kUsage) << status;
    std::stringstream err;
    err << std::ifstream(dir.path() / "err").rdbuf();
    EXPECT_THAT(err.str(), HasSubstr("cannot write the output to stdout"));
  }
  ExpectError(Rcmik(dir, track + " --out ''"), kUsage, "--out: must not be empty");
}

TEST(CliScenarioTest, BadPointsAndManipulabilityValues) {
  const TempDir dir;
  const std::string scenario = DataFile("scenarios/kc1_helix_rcm.yaml");
  ExpectError(Rcmik(dir, "track --scenario " + scenario + " --solver hqp --points -1"), kUsage,
              "--points");
  // A scenario file's bound on path.points (this ended in std::bad_alloc).
  ExpectError(Rcmik(dir, "track --scenario " + scenario + " --solver hqp --points 2000000000"),
              kUsage, "--points: must be between 1 and 1000000");
  ExpectError(Rcmik(dir, Track(scenario) + " --manipulability maybe"), kUsage, "--manipulability");
  // CLI11 alone had read 0x10 as 16 and 010 as 8 points (hexadecimal, octal).
  ExpectError(Rcmik(dir, "track --scenario " + scenario + " --solver hqp --points 0x10"), kUsage,
              "--points: expected a decimal integer, got '0x10'");
  const CliRun leading_zero = Rcmik(
      dir, "track --scenario " + scenario + " --solver hqp --manipulability off --points 010");
  EXPECT_EQ(leading_zero.exit_code, kOk) << leading_zero.err;
  EXPECT_THAT(leading_zero.out, HasSubstr("\"points\": 10,"));
  ExpectError(Rcmik(dir, "track --scenario " + scenario + " --solver hqp --points +-5"), kUsage,
              "--points: expected a decimal integer, got '+-5'");
  // Past the int of --points, CLI11's own message had been "Could not convert".
  ExpectError(Rcmik(dir, "track --scenario " + scenario + " --solver hqp --points 2147483648"),
              kUsage, "--points: '2147483648' is out of range (at most 2147483647)");
  ExpectError(Rcmik(dir, "suite --jobs 0x2 --cases 1"), kUsage,
              "--jobs: expected a decimal integer");
  ExpectError(Rcmik(dir, "suite --seed 99999999999999999999999 --cases 1"), kUsage,
              "--seed: '99999999999999999999999' is out of range");
  ExpectError(Rcmik(dir, "compare --max-time-ms 0x1p3"), kUsage,
              "--max-time-ms: expected a decimal number, got '0x1p3'");
}

// Numerical failure is a status, not an error: exit 0 and the summary counts
// the points that did not converge.
TEST(CliScenarioTest, UnreachablePathAndFarTrocarExitZeroWithUnconvergedPoints) {
  const TempDir dir;
  const std::string far_path = dir.Write(
      "far_path.yaml",
      ScenarioText("kc1_helix_rcm", {{"center: [0.468, -0.024,", "center: [100.0, 100.0,"},
                                     {"max_time_ms: 10.0", "max_time_ms: 2.0"}}));
  const CliRun run = Rcmik(dir, Track(far_path));
  EXPECT_EQ(run.exit_code, kOk) << run.err;
  EXPECT_THAT(run.out, AllOf(HasSubstr("\"points\": 3"), HasSubstr("\"converged\": 0"),
                             HasSubstr("\"joint_limit_violations\": 0")));
  const std::string far_trocar = dir.Write(
      "far_trocar.yaml",
      ScenarioText("kc1_helix_rcm", {{"trocar: [0.406, -0.024,", "trocar: [1000.0, 1000.0,"},
                                     {"max_time_ms: 10.0", "max_time_ms: 2.0"}}));
  const CliRun trocar_run = Rcmik(dir, Track(far_trocar));
  EXPECT_EQ(trocar_run.exit_code, kOk) << trocar_run.err;
  EXPECT_THAT(trocar_run.out,
              AllOf(HasSubstr("\"points\": 3"), HasSubstr("\"joint_limit_violations\": 0")));
}

}  // namespace
}  // namespace rcmik
