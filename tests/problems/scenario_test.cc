// Scenario files: the paper's four scenarios (and the CSV example) load with
// the values of docs/chains.md, q0 is optional (start: auto), and every
// malformed file gives an InputError naming the file and the key. Bad files are written to a fresh
// temp dir.
#include "rcmik/problems/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "tests/support/input_error_message.h"

namespace rcmik {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

// Values parsed from decimal text are reproduced exactly or to a few ulps.
constexpr double kExactTolerance = 1e-15;
// chains.md: at q0 link_ee is within 1 mm of the path centre ...
constexpr double kQ0CentreDistance = 1e-3;
// ... and the shaft passes 0.11 mm (KC-1) / 1.25 mm (KC-2) from the trocar.
constexpr double kQ0RcmErrorKc1 = 0.2e-3;
constexpr double kQ0RcmErrorKc2 = 1.5e-3;

std::string DataPath(const std::string& relative) {
  return (fs::path(RCMIK_DATA_DIR) / relative).lexically_normal().string();
}

Matrix3 RUp() {
  Matrix3 R;
  R << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return R;
}

Matrix3 RDown() {
  Matrix3 R;
  R << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return R;
}

VectorX Q0(int tool_joints) {
  VectorX q = VectorX::Zero(7 + tool_joints);
  q[1] = -0.17;
  q[3] = 1.31;
  q[5] = 1.57;
  return q;
}

void ExpectVectorNear(const VectorX& actual, const VectorX& expected, double tolerance) {
  ASSERT_EQ(actual.size(), expected.size());
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), tolerance)
      << "actual   " << actual.transpose() << "\nexpected " << expected.transpose();
}

void ExpectMatrixEq(const Matrix3& actual, const Matrix3& expected) {
  EXPECT_TRUE(actual == expected) << "actual\n" << actual << "\nexpected\n" << expected;
}

// The paper's scenario files carry no gains: every gain is rcmik's default,
// Table I in rcmik's form except K_w (docs/scenarios.md "Gain mapping").
void ExpectPaperGains(const SolverSettings& s) {
  EXPECT_EQ(s.gains.K_t1, 1.0);
  EXPECT_EQ(s.gains.K_t2, 1.0);
  EXPECT_EQ(s.gains.K_t3, 1e-6);
  EXPECT_EQ(s.gains.K_r1, 1.0);
  EXPECT_EQ(s.gains.K_r2, 1.0);
  EXPECT_EQ(s.gains.K_r3, 2.5);
  EXPECT_EQ(s.gains.K_d1, 1e-5);
  EXPECT_EQ(s.gains.K_d2, 1e-9);
  EXPECT_EQ(s.gains.K_w1, 1e4);
  EXPECT_EQ(s.gains.K_w2, 1e4);
  EXPECT_EQ(s.dt, 1.0);
  EXPECT_EQ(s.max_error, 1e-5);
  EXPECT_EQ(s.rcm_error_max, 1e-5);
  EXPECT_EQ(s.max_iterations, 10000);
  EXPECT_EQ(s.max_time_ms, 10.0);
  EXPECT_TRUE(s.manipulability);
  EXPECT_EQ(s.Validate(), "");
}

// ---- The paper's scenarios ----

struct PaperScenario {
  const char* name;
  const char* urdf;
  int joints;
  bool rcm;
  const char* shaft_to;
  PathType type;
  Vector3 center;
  bool r_down;
};

// Readable parameter names in test output instead of a byte dump.
void PrintTo(const PaperScenario& p, std::ostream* os) { *os << p.name; }

class PaperScenarioTest : public ::testing::TestWithParam<PaperScenario> {};

TEST_P(PaperScenarioTest, LoadsWithTheValuesOfChainsMd) {
  const PaperScenario& p = GetParam();
  const std::string file = DataPath(std::string("scenarios/") + p.name + ".yaml");
  const Scenario s = LoadScenario(file);
  EXPECT_EQ(s.name, p.name);
  EXPECT_EQ(s.file, file);
  EXPECT_THAT(s.description, Not(::testing::IsEmpty()));
  // ../urdf/kcN.urdf resolved against data/scenarios/.
  EXPECT_EQ(s.chain.urdf, DataPath(std::string("urdf/") + p.urdf));
  EXPECT_EQ(s.chain.base, "base_link");
  EXPECT_EQ(s.chain.tip, "link_ee");
  ASSERT_EQ(s.rcm.has_value(), p.rcm);
  if (p.rcm) {
    EXPECT_EQ(s.rcm->trocar, Vector3(0.406, -0.024, 0.415));
    EXPECT_EQ(s.rcm->shaft_from, "interface_link");
    EXPECT_EQ(s.rcm->shaft_to, p.shaft_to);
  }
  ExpectVectorNear(s.q0, Q0(p.joints - 7), 0.0);
  EXPECT_EQ(s.path.type, p.type);
  EXPECT_EQ(s.path.center, p.center);
  EXPECT_EQ(s.path.points, 100);
  if (p.type == PathType::kHelix) {
    EXPECT_EQ(s.path.radius, 0.035);
  } else {
    EXPECT_EQ(s.path.amplitudes, Vector3(0.04, 0.04, 0.02));
  }
  ExpectMatrixEq(s.path.orientation, p.r_down ? RDown() : RUp());
  ExpectPaperGains(s.solver);
}

TEST_P(PaperScenarioTest, InstantiatesTheModelRcmAndPath) {
  const PaperScenario& p = GetParam();
  const Scenario s = LoadScenario(DataPath(std::string("scenarios/") + p.name + ".yaml"));
  const ScenarioInstance instance = InstantiateScenario(s);
  EXPECT_EQ(instance.model.num_joints(), p.joints);
  EXPECT_EQ(instance.model.tip_link(), "link_ee");
  ASSERT_EQ(instance.path.size(), 100u);
  const Vector3 first =
      p.type == PathType::kHelix ? Vector3(p.center + Vector3(0.035, 0, 0)) : Vector3(p.center);
  EXPECT_LT((instance.path[0].translation() - first).norm(), kExactTolerance)
      << "path[0] " << instance.path[0].translation().transpose() << ", expected "
      << first.transpose();
  EXPECT_EQ(InstantiateScenario(s, 7).path.size(), 7u);

  // The facts of chains.md at q0: link_ee near the path centre, shaft near the trocar.
  Data data(instance.model);
  ForwardKinematics(instance.model, data, s.q0);
  const Vector3 p_ee = data.X_BF[instance.model.tip_frame()].translation();
  EXPECT_LT((p_ee - p.center).norm(), kQ0CentreDistance)
      << "link_ee at q0: " << p_ee.transpose() << ", centre " << p.center.transpose();
  ASSERT_EQ(instance.rcm.has_value(), p.rcm);
  if (p.rcm) {
    EXPECT_EQ(instance.model.frames()[instance.rcm->pre_frame].link, "interface_link");
    EXPECT_EQ(instance.model.frames()[instance.rcm->post_frame].link, p.shaft_to);
    RcmState state(instance.model);
    ASSERT_TRUE(ComputeRcm(instance.model, data, *instance.rcm, state));
    EXPECT_LT(state.error, p.joints == 9 ? kQ0RcmErrorKc1 : kQ0RcmErrorKc2);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Paper, PaperScenarioTest,
    ::testing::Values(PaperScenario{"kc1_helix_rcm", "kc1.urdf", 9, true, "pitch_link",
                                    PathType::kHelix, Vector3(0.468, -0.024, 0.279), true},
                      PaperScenario{"kc2_helix_rcm", "kc2.urdf", 11, true, "pitch_link_1",
                                    PathType::kHelix, Vector3(0.476, -0.025, 0.264), false},
                      PaperScenario{"kc1_lissajous", "kc1.urdf", 9, false, "", PathType::kLissajous,
                                    Vector3(0.468, -0.024, 0.279), true},
                      PaperScenario{"kc2_lissajous", "kc2.urdf", 11, false, "",
                                    PathType::kLissajous, Vector3(0.476, -0.025, 0.264), false}),
    [](const ::testing::TestParamInfo<PaperScenario>& param) { return param.param.name; });

TEST(CsvScenarioTest, LoadsTheExamplePathRelativeToTheScenario) {
  const Scenario s = LoadScenario(DataPath("scenarios/kc2_csv_rcm.yaml"));
  EXPECT_EQ(s.path.type, PathType::kCsv);
  EXPECT_EQ(s.path.file, DataPath("paths/example_path.csv"));
  ASSERT_TRUE(s.rcm.has_value());
  EXPECT_EQ(s.rcm->shaft_to, "pitch_link_1");
  ExpectPaperGains(s.solver);
  const ScenarioInstance instance = InstantiateScenario(s);
  ASSERT_EQ(instance.path.size(), 10u);
  const std::vector<Pose> helix = HelixPath(Vector3(0.476, -0.025, 0.264), 0.035, 100, RUp());
  for (std::size_t i = 0; i < instance.path.size(); ++i) {
    EXPECT_LT((instance.path[i].translation() - helix[i].translation()).norm(), 1e-14) << i;
  }
  EXPECT_EQ(InstantiateScenario(s, 3).path.size(), 3u);
}

// ---- Bad files ----

// A fresh directory per test (tests may run in parallel processes).
class ScenarioFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    dir_ = fs::temp_directory_path() /
           ("rcmik_scenario_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path file = dir_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file.string();
  }

  std::string LoadError(const std::string& text, const std::string& name = "case.yaml") {
    const std::string file = Write(name, text);
    return InputErrorMessage([&] { LoadScenario(file); });
  }

  fs::path dir_;
};

// A valid KC-1 scenario; the error cases edit one line of it.
std::string BaseYaml() {
  return "chain:\n"
         "  urdf: " +
         DataPath("urdf/kc1.urdf") +
         "\n"
         "  base: base_link\n"
         "  tip: link_ee\n"
         "rcm:\n"
         "  trocar: [0.406, -0.024, 0.415]\n"
         "  shaft_from: interface_link\n"
         "  shaft_to: pitch_link\n"
         "q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]\n"
         "path:\n"
         "  type: helix\n"
         "  center: [0.468, -0.024, 0.279]\n"
         "  radius: 0.035\n"
         "  points: 100\n"
         "  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]\n"
         "solver:\n"
         "  gains:\n"
         "    K_t1: 1.0\n"
         "    K_d1: 1.0e-5\n"
         "  dt: 1.0\n"
         "  max_iterations: 10000\n"
         "  manipulability: true\n";
}

// BaseYaml with each `from` (which must occur) replaced by `to`.
std::string Edit(std::vector<std::pair<std::string, std::string>> edits) {
  std::string text = BaseYaml();
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) {
      ADD_FAILURE() << "test bug: '" << from << "' is not in the base scenario";
      continue;
    }
    text.replace(at, from.size(), to);
  }
  return text;
}

TEST_F(ScenarioFileTest, TheBaseScenarioLoads) {
  const std::string file = Write("case.yaml", BaseYaml());
  const Scenario s = LoadScenario(file);
  EXPECT_EQ(s.name, "case");
  EXPECT_TRUE(s.description.empty());
  // Keys left out keep their defaults (rcmik/problems/settings.h).
  EXPECT_EQ(s.solver.gains.K_t3, TaskGains().K_t3);
  EXPECT_EQ(s.solver.max_time_ms, SolverSettings().max_time_ms);
  // No solver section at all: all defaults.
  const std::string no_solver = BaseYaml().substr(0, BaseYaml().find("solver:"));
  const Scenario d = LoadScenario(Write("defaults.yaml", no_solver));
  EXPECT_EQ(d.solver.gains.K_r3, TaskGains().K_r3);
  EXPECT_EQ(d.solver.max_iterations, SolverSettings().max_iterations);
  // rcmik's step cap is a key too.
  const Scenario m = LoadScenario(
      Write("max_step.yaml", Edit({{"  dt: 1.0\n", "  dt: 1.0\n  max_step: 0.05\n"}})));
  EXPECT_EQ(m.solver.max_step, 0.05);
  EXPECT_EQ(s.solver.max_step, SolverSettings().max_step);
}

// The YAML core schema's tags for numbers and booleans (!!float, !!int,
// !!bool) say what a plain scalar would; a number may be tagged either.
TEST_F(ScenarioFileTest, CoreSchemaTagsOfNumbersAndBooleansAreAccepted) {
  const Scenario s = LoadScenario(
      Write("tags.yaml", Edit({{"radius: 0.035", "radius: !!float 0.04"},
                               {"points: 100", "points: !!int 50"},
                               {"max_iterations: 10000", "max_iterations: !!int 300"},
                               {"dt: 1.0", "dt: !!int 2"},
                               {"manipulability: true", "manipulability: !!bool false"}})));
  EXPECT_EQ(s.path.radius, 0.04);
  EXPECT_EQ(s.path.points, 50);
  EXPECT_EQ(s.solver.max_iterations, 300);
  EXPECT_EQ(s.solver.dt, 2.0);
  EXPECT_FALSE(s.solver.manipulability);
}

TEST_F(ScenarioFileTest, RcmMayBeLeftOutOrNull) {
  const std::string rcm_block =
      "rcm:\n  trocar: [0.406, -0.024, 0.415]\n  shaft_from: interface_link\n"
      "  shaft_to: pitch_link\n";
  EXPECT_FALSE(LoadScenario(Write("a.yaml", Edit({{rcm_block, ""}}))).rcm.has_value());
  EXPECT_FALSE(LoadScenario(Write("b.yaml", Edit({{rcm_block, "rcm: null\n"}}))).rcm.has_value());
}

// q0 is optional: without it the start is `auto` (rcmik/solvers/tracking.h
// StartConfiguration finds one); with it the default stays `q0`.
TEST_F(ScenarioFileTest, Q0MayBeLeftOutAndTheStartIsThenAuto) {
  const std::string q0_line = "q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]\n";
  const Scenario none = LoadScenario(Write("none.yaml", Edit({{q0_line, ""}})));
  EXPECT_EQ(none.start, StartMode::kAuto);
  EXPECT_EQ(none.q0.size(), 0);
  EXPECT_NO_THROW(InstantiateScenario(none, 5));
  const Scenario explicit_auto =
      LoadScenario(Write("auto.yaml", Edit({{q0_line, "start: auto\n"}})));
  EXPECT_EQ(explicit_auto.start, StartMode::kAuto);
  EXPECT_EQ(explicit_auto.q0.size(), 0);

  EXPECT_EQ(LoadScenario(Write("q0.yaml", BaseYaml())).start, StartMode::kQ0);
  EXPECT_EQ(LoadScenario(Write("start_q0.yaml", Edit({{"q0:", "start: q0\nq0:"}}))).start,
            StartMode::kQ0);
  const Scenario first =
      LoadScenario(Write("first.yaml", Edit({{"q0:", "start: first_point\nq0:"}})));
  EXPECT_EQ(first.start, StartMode::kFirstPoint);
  EXPECT_EQ(first.q0.size(), 9);
}

TEST_F(ScenarioFileTest, RelativeFilesResolveAgainstTheScenarioDirectory) {
  std::ifstream urdf(DataPath("urdf/kc1.urdf"));
  std::stringstream text;
  text << urdf.rdbuf();
  Write("robots/kc1.urdf", text.str());
  Write("paths/p.csv", "0.5,0,0.3,1,0,0,0\n0.5,0.01,0.3,1,0,0,0\n");
  const std::string file =
      Write("scenarios/s.yaml",
            Edit({{"urdf: " + DataPath("urdf/kc1.urdf"), "urdf: ../robots/kc1.urdf"},
                  {"  center: [0.468, -0.024, 0.279]\n  radius: 0.035\n  points: 100\n"
                   "  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]\n",
                   "  file: ../paths/p.csv\n"},
                  {"type: helix", "type: csv"}}));
  const Scenario s = LoadScenario(file);
  EXPECT_EQ(s.chain.urdf, (dir_ / "robots/kc1.urdf").lexically_normal().string());
  EXPECT_EQ(s.path.file, (dir_ / "paths/p.csv").lexically_normal().string());
  EXPECT_EQ(InstantiateScenario(s).path.size(), 2u);
}

TEST_F(ScenarioFileTest, MissingFileEmptyFileAndSyntaxErrors) {
  const std::string missing = (dir_ / "nothere.yaml").string();
  EXPECT_THAT(InputErrorMessage([&] { LoadScenario(missing); }),
              HasSubstr(missing + ": scenario file not found"));
  EXPECT_THAT(InputErrorMessage([&] { LoadScenario(dir_.string()); }),
              HasSubstr(dir_.string() + ": is a directory"));
  EXPECT_THAT(InputErrorMessage([&] { LoadScenario("/dev/zero"); }),
              HasSubstr("/dev/zero: is a device, not a scenario file"));
  EXPECT_THAT(LoadError(""), HasSubstr("case.yaml: the file is empty"));
  EXPECT_THAT(LoadError("# only a comment\n"), HasSubstr("case.yaml: the file is empty"));
  EXPECT_THAT(LoadError("chain:\n  urdf: a.urdf\n  base: [base_link, \n"),
              AllOf(HasSubstr("case.yaml: YAML syntax error at line "), HasSubstr("column")));
  EXPECT_THAT(LoadError("chain:\n  urdf: a\n bad indentation: 1\n"),
              HasSubstr("case.yaml: YAML syntax error at line 3"));
  EXPECT_THAT(LoadError("- 1\n- 2\n"), HasSubstr("case.yaml: expected a mapping, got a list"));
  // A second document would not be read (it was ignored); a trailing "---" is no document.
  EXPECT_THAT(LoadError("description: a\n---\ncolour: red\n"),
              HasSubstr("case.yaml: a second YAML document at line 3"));
  EXPECT_THAT(LoadError("just text\n"),
              HasSubstr("case.yaml: expected a mapping, got 'just text'"));
}

TEST_F(ScenarioFileTest, InstantiateRevalidatesAScenarioEditedInCode) {
  const Scenario good = LoadScenario(Write("case.yaml", BaseYaml()));
  const std::string file = good.file;
  {
    Scenario s = good;
    s.q0.resize(3);
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": q0: expected 9 values"));
  }
  {
    Scenario s = good;
    s.q0[5] = 2.5;
    EXPECT_THAT(
        InputErrorMessage([&] { InstantiateScenario(s); }),
        HasSubstr(file + ": q0[5] (joint_6): 2.5 is outside the joint limits [-2.23, 2.23]"));
  }
  {
    Scenario s = good;
    s.path.orientation(0, 0) = 0.5;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": path.orientation: is not a rotation matrix"));
  }
  {
    Scenario s = good;
    s.path.points = 1;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": path.points: must be between 2 and"));
  }
  {
    Scenario s = good;
    s.rcm->shaft_to = "nowhere";
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": rcm.shaft_to: link 'nowhere' is not on the chain"));
  }
  {
    Scenario s = good;
    s.solver.gains.K_w2 = 0.0;
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr(file + ": solver.gains.K_w2 must be a finite number > 0"));
  }
  {
    Scenario s = good;
    s.file.clear();  // built in code: messages say <scenario>
    s.chain.tip = "no_such_link";
    EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(s); }),
                HasSubstr("<scenario>: chain: " + DataPath("urdf/kc1.urdf") +
                          ": no link named 'no_such_link'"));
  }
  EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(good, -2); }),
              HasSubstr(file + ": points override must be between 0 and 1000000 (got -2)"));
  EXPECT_EQ(InstantiateScenario(good, 1).path.size(), 1u);  // an override may ask for one point
}

// retry_seeds: TrackPath's retry of a point that fails against the joint
// limits from earlier points' q (rcmik/solvers/tracking.h), 0 to 64.
TEST_F(ScenarioFileTest, RetrySeedsIsACountOfEarlierPoints) {
  EXPECT_EQ(LoadScenario(Write("case.yaml", BaseYaml())).retry_seeds, kDefaultRetrySeeds);
  EXPECT_EQ(LoadScenario(Write("off.yaml", "retry_seeds: 0\n" + BaseYaml())).retry_seeds, 0);
  EXPECT_EQ(LoadScenario(Write("most.yaml", "retry_seeds: 64\n" + BaseYaml())).retry_seeds, 64);
  EXPECT_THAT(LoadError("retry_seeds: 65\n" + BaseYaml()),
              HasSubstr("case.yaml: retry_seeds: must be between 0 and 64 (earlier points)"));
  EXPECT_THAT(LoadError("retry_seeds: -1\n" + BaseYaml()),
              HasSubstr("case.yaml: retry_seeds: must be between 0 and 64"));
  EXPECT_THAT(LoadError("retry_seeds: 2.5\n" + BaseYaml()),
              HasSubstr("case.yaml: retry_seeds: expected an integer"));
  Scenario edited = LoadScenario(Write("case.yaml", BaseYaml()));
  edited.retry_seeds = 100;
  EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(edited); }),
              HasSubstr(": retry_seeds: must be between 0 and 64"));
}

// Finite keys whose poses or trocars overflow (a helper's hostile inputs:
// the path then reached the solvers as inf and every output said -nan).
TEST_F(ScenarioFileTest, PathsAndTrocarsThatOverflowAreRefused) {
  const std::string helix =
      Write("helix.yaml", Edit({{"  center: [0.468, -0.024, 0.279]\n  radius: 0.035\n",
                                 "  center: [1.7e308, 0, 0]\n  radius: 1.0e308\n"}}));
  const Scenario h = LoadScenario(helix);
  EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(h); }),
              HasSubstr(helix + ": path (center, radius): the pose of path point 0 is not "
                                "finite (overflow)"));
  const std::string period =
      Write("period.yaml", Edit({{"  shaft_to: pitch_link\n",
                                  "  shaft_to: pitch_link\n"
                                  "  motion: {amplitude: [0, 0, 0.005], period: 1.0e-320}\n"}}));
  const Scenario p = LoadScenario(period);
  EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(p); }),
              HasSubstr(period + ": rcm.motion: the trocar at path point 1 is not finite"));
  const std::string trocar = Write(
      "trocar.yaml", Edit({{"  trocar: [0.406, -0.024, 0.415]\n  shaft_from: interface_link\n"
                            "  shaft_to: pitch_link\n",
                            "  trocar: [1.7e308, -0.024, 0.415]\n  shaft_from: interface_link\n"
                            "  shaft_to: pitch_link\n"
                            "  motion: {amplitude: [1.0e308, 0, 0], period: 4}\n"}}));
  const Scenario t = LoadScenario(trocar);
  EXPECT_THAT(InputErrorMessage([&] { InstantiateScenario(t); }),
              HasSubstr(trocar + ": rcm.motion: the trocar at path point 1 is not finite"));
}

TEST_F(ScenarioFileTest, CsvPathErrorsNameTheScenarioKeyAndTheCsvLine) {
  const std::string csv_path = "  type: csv\n  file: p.csv\n";
  const std::string helix =
      "  type: helix\n  center: [0.468, -0.024, 0.279]\n  radius: 0.035\n  points: 100\n"
      "  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]\n";
  const std::string yaml = Edit({{helix, csv_path}});

  Write("p.csv", "x,y,z,qw,qx,qy,qz\n");
  EXPECT_THAT(LoadError(yaml), AllOf(HasSubstr("case.yaml: path.file: "),
                                     HasSubstr("p.csv: the CSV path has no poses")));
  Write("p.csv", "x,y,z,qw,qx,qy,qz\n0.5,0,0.3,1,0,0,0\n");
  EXPECT_THAT(LoadError(yaml),
              AllOf(HasSubstr("case.yaml: path.file: "),
                    HasSubstr("the CSV path has 1 pose; a path needs at least 2")));
  Write("p.csv", "x,y,z,qw,qx,qy,qz\n0.5,0,0.3,1,0,0,0\n0.5,0,0.3,1,0,0\n");
  EXPECT_THAT(LoadError(yaml),
              AllOf(HasSubstr("case.yaml: path.file: "), HasSubstr("p.csv:3: expected 7 columns")));
  std::filesystem::remove(dir_ / "p.csv");
  EXPECT_THAT(LoadError(yaml), AllOf(HasSubstr("case.yaml: path.file: "),
                                     HasSubstr("p.csv: cannot open CSV path file")));
  EXPECT_THAT(LoadError(Edit({{helix, "  type: csv\n"}})),
              HasSubstr("case.yaml: path.file: missing required key"));
  EXPECT_THAT(
      LoadError(Edit({{helix, csv_path + "  orientation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"}})),
      HasSubstr("case.yaml: path.orientation: not used by path type 'csv'"));
}

// One edit of the base scenario and the message it must give (after "case.yaml: ").
struct ErrorCase {
  const char* name;
  std::vector<std::pair<std::string, std::string>> edits;
  std::string message;
};

void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name << ": " << c.message; }

class ScenarioErrorTest : public ScenarioFileTest,
                          public ::testing::WithParamInterface<ErrorCase> {};

TEST_P(ScenarioErrorTest, GivesAnInputErrorNamingTheFileAndKey) {
  const std::string message = LoadError(Edit(GetParam().edits));
  EXPECT_THAT(message, HasSubstr((dir_ / "case.yaml").string() + ": " + GetParam().message));
}

const char kUrdfLine[] = "  base: base_link\n";
const char kHelixKeys[] =
    "  center: [0.468, -0.024, 0.279]\n  radius: 0.035\n  points: 100\n"
    "  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]\n";

INSTANTIATE_TEST_SUITE_P(
    Keys, ScenarioErrorTest,
    ::testing::Values(
        // Unknown and duplicate keys, at every level.
        ErrorCase{"UnknownTopLevelKey", {{"q0:", "colour: red\nq0:"}}, "colour: unknown key"},
        ErrorCase{"UnknownStart",
                  {{"q0:", "start: sideways\nq0:"}},
                  "start: unknown start 'sideways' (expected q0, first_point or auto)"},
        ErrorCase{"StartNotAString", {{"q0:", "start: [1]\nq0:"}}, "start: expected a string"},
        ErrorCase{"UnknownChainKey",
                  {{kUrdfLine, "  bass: base_link\n"}},
                  "chain.bass: unknown key (expected one of: urdf, base, tip)"},
        ErrorCase{"UnknownRcmKey", {{"  trocar:", "  trocer:"}}, "rcm.trocer: unknown key"},
        ErrorCase{"UnknownPathKey", {{"  radius:", "  radus:"}}, "path.radus: unknown key"},
        ErrorCase{"UnknownSolverKey",
                  {{"  max_iterations:", "  max_iter:"}},
                  "solver.max_iter: unknown key"},
        ErrorCase{"UnknownGainKey", {{"    K_t1:", "    K_t4:"}}, "solver.gains.K_t4: unknown key"},
        ErrorCase{"DuplicateKey",
                  {{"  radius: 0.035\n", "  radius: 0.035\n  radius: 0.02\n"}},
                  "path.radius: duplicate key"},
        ErrorCase{"KeyNotUsedByTheType",
                  {{"  radius: 0.035\n", "  radius: 0.035\n  file: a.csv\n"}},
                  "path.file: not used by path type 'helix'"},
        // Missing required keys.
        ErrorCase{"MissingChain",
                  {{"chain:\n  urdf: " + DataPath("urdf/kc1.urdf") +
                        "\n  base: base_link\n  tip: link_ee\n",
                    ""}},
                  "chain: missing required key"},
        ErrorCase{"MissingChainUrdf",
                  {{"  urdf: " + DataPath("urdf/kc1.urdf") + "\n", ""}},
                  "chain.urdf: missing required key"},
        ErrorCase{"MissingChainBase", {{kUrdfLine, ""}}, "chain.base: missing required key"},
        ErrorCase{"MissingChainTip", {{"  tip: link_ee\n", ""}}, "chain.tip: missing required key"},
        ErrorCase{"MissingRcmShaftTo",
                  {{"  shaft_to: pitch_link\n", ""}},
                  "rcm.shaft_to: missing required key"},
        // q0 may be left out (start: auto), but `start: q0` and `first_point` need it,
        // and `start: auto` does not use it.
        ErrorCase{"StartQ0WithoutQ0",
                  {{"q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]\n", "start: q0\n"}},
                  "q0: missing required key (start: q0 starts from q0; leave out start, or "
                  "write start: auto"},
        ErrorCase{
            "FirstPointWithoutQ0",
            {{"q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]\n", "start: first_point\n"}},
            "q0: missing required key (start: first_point starts from q0"},
        ErrorCase{"EmptyQ0",
                  {{"q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]", "q0: []"}},
                  "q0: expected one value per joint, got an empty list"},
        ErrorCase{"AutoWithQ0", {{"q0:", "start: auto\nq0:"}}, "q0: not used by start: auto"},
        ErrorCase{"BogusStartWithoutQ0",
                  {{"q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]\n", "start: bogus\n"}},
                  "start: unknown start 'bogus' (expected q0, first_point or auto)"},
        ErrorCase{"MissingPathType", {{"  type: helix\n", ""}}, "path.type: missing required key"},
        ErrorCase{"MissingOrientation",
                  {{"  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]\n", ""}},
                  "path.orientation: missing required key"},
        ErrorCase{"MissingHelixCenter",
                  {{"  center: [0.468, -0.024, 0.279]\n", ""}},
                  "path.center: missing required key"},
        ErrorCase{
            "MissingHelixRadius", {{"  radius: 0.035\n", ""}}, "path.radius: missing required key"},
        ErrorCase{
            "MissingHelixPoints", {{"  points: 100\n", ""}}, "path.points: missing required key"},
        ErrorCase{"MissingLissajousAmplitudes",
                  {{"type: helix", "type: lissajous"}, {"  radius: 0.035\n", ""}},
                  "path.amplitudes: missing required key"},
        ErrorCase{"RadiusInALissajous",
                  {{"type: helix", "type: lissajous"}},
                  "path.radius: not used by path type 'lissajous'"},
        // Wrong types.
        ErrorCase{"GainNotANumber",
                  {{"K_t1: 1.0", "K_t1: abc"}},
                  "solver.gains.K_t1: expected a number, got 'abc'"},
        ErrorCase{"GainIsAList",
                  {{"K_t1: 1.0", "K_t1: [1.0]"}},
                  "solver.gains.K_t1: expected a number, got a list"},
        ErrorCase{"GainIsNull",
                  {{"K_t1: 1.0", "K_t1:"}},
                  "solver.gains.K_t1: expected a number, got nothing (null)"},
        ErrorCase{"QuotedNumber",
                  {{"radius: 0.035", "radius: \"0.035\""}},
                  "path.radius: expected a number, got the string '0.035' (quoted)"},
        ErrorCase{"TaggedNumber",
                  {{"radius: 0.035", "radius: !!str 0.035"}},
                  "path.radius: expected a number, got '0.035' tagged tag:yaml.org,2002:str"},
        ErrorCase{"QuotedInteger",
                  {{"points: 100", "points: '100'"}},
                  "path.points: expected an integer, got the string '100' (quoted)"},
        ErrorCase{"FloatTaggedInteger",
                  {{"points: 100", "points: !!float 100"}},
                  "path.points: expected an integer, got '100' tagged tag:yaml.org,2002:float"},
        ErrorCase{"QuotedBool",
                  {{"manipulability: true", "manipulability: \"true\""}},
                  "solver.manipulability: expected true or false, got the string 'true' "
                  "(quoted)"},
        ErrorCase{"PointsNotAnInteger",
                  {{"points: 100", "points: 100.5"}},
                  "path.points: expected an integer, got '100.5'"},
        // An integer too long for 64 bits is out of range like one of 40 bits
        // (a helper's sweep: it was "expected an integer").
        ErrorCase{"PointsBeyondAnyInteger",
                  {{"points: 100", "points: 99999999999999999999999"}},
                  "path.points: integer out of range: 99999999999999999999999"},
        // It had been read as -5 (the '+' stripped before from_chars).
        ErrorCase{"PointsWithTwoSigns",
                  {{"points: 100", "points: +-5"}},
                  "path.points: expected an integer, got '+-5'"},
        ErrorCase{"MaxIterationsNotAnInteger",
                  {{"max_iterations: 10000", "max_iterations: many"}},
                  "solver.max_iterations: expected an integer, got 'many'"},
        ErrorCase{"ManipulabilityNotABool",
                  {{"manipulability: true", "manipulability: maybe"}},
                  "solver.manipulability: expected true or false, got 'maybe'"},
        ErrorCase{"BaseIsAList",
                  {{"base: base_link", "base: [base_link]"}},
                  "chain.base: expected a string, got a list"},
        ErrorCase{"ChainIsAScalar",
                  {{"chain:\n  urdf: " + DataPath("urdf/kc1.urdf") +
                        "\n  base: base_link\n  tip: link_ee\n",
                    "chain: kc1\n"}},
                  "chain: expected a mapping, got 'kc1'"},
        ErrorCase{"PathIsAList",
                  {{"path:\n  type: helix\n" + std::string(kHelixKeys), "path: [1]\n"}},
                  "path: expected a mapping, got a list"},
        ErrorCase{"CenterIsANumber",
                  {{"center: [0.468, -0.024, 0.279]", "center: 0.468"}},
                  "path.center: expected a list of 3 numbers, got '0.468'"},
        ErrorCase{"Q0IsAMapping",
                  {{"q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]", "q0: {a: 1}"}},
                  "q0: expected a list of numbers, got a mapping"},
        ErrorCase{"Q0ElementNotANumber",
                  {{"q0: [0.0, -0.17,", "q0: [0.0, x,"}},
                  "q0[1]: expected a number, got 'x'"},
        ErrorCase{"TypeIsAList",
                  {{"type: helix", "type: [helix]"}},
                  "path.type: expected a string, got a list"},
        // Non-finite numbers.
        ErrorCase{"RadiusInfinite",
                  {{"radius: 0.035", "radius: .inf"}},
                  "path.radius: expected a finite number, got '.inf'"},
        ErrorCase{"Q0NaN",
                  {{"q0: [0.0, -0.17,", "q0: [0.0, .nan,"}},
                  "q0[1]: expected a finite number, got '.nan'"},
        ErrorCase{"TrocarOverflow",
                  {{"trocar: [0.406,", "trocar: [1e999,"}},
                  "rcm.trocar[0]: expected a finite number, got '1e999'"},
        ErrorCase{"DtMinusInf",
                  {{"dt: 1.0", "dt: -.inf"}},
                  "solver.dt: expected a finite number, got '-.inf'"},
        // Lists of the wrong length.
        ErrorCase{"TrocarTooShort",
                  {{"[0.406, -0.024, 0.415]", "[0.406, -0.024]"}},
                  "rcm.trocar: expected a list of 3 numbers, got 2"},
        ErrorCase{"CenterTooLong",
                  {{"[0.468, -0.024, 0.279]", "[0.468, -0.024, 0.279, 1]"}},
                  "path.center: expected a list of 3 numbers, got 4"},
        ErrorCase{"OrientationTwoRows",
                  {{"[[0, 0, 1], [1, 0, 0], [0, 1, 0]]", "[[0, 0, 1], [1, 0, 0]]"}},
                  "path.orientation: expected 3 rows"},
        ErrorCase{"OrientationRowTooLong",
                  {{"[[0, 0, 1], [1, 0, 0], [0, 1, 0]]", "[[0, 0, 1], [1, 0, 0, 0], [0, 1, 0]]"}},
                  "path.orientation[1]: expected a list of 3 numbers, got 4"},
        // Paths.
        ErrorCase{"OnePoint",
                  {{"points: 100", "points: 1"}},
                  "path.points: must be between 2 and 1000000 (got 1)"},
        ErrorCase{"ZeroPoints", {{"points: 100", "points: 0"}}, "path.points: must be between 2"},
        ErrorCase{"NegativeRadius",
                  {{"radius: 0.035", "radius: -0.035"}},
                  "path.radius: must be > 0 (got -0.035)"},
        ErrorCase{"UnknownPathType",
                  {{"type: helix", "type: spiral"}},
                  "path.type: unknown path type 'spiral' (expected helix, lissajous or csv)"},
        ErrorCase{"OrientationNotOrthogonal",
                  {{"[[0, 0, 1], [1, 0, 0], [0, 1, 0]]", "[[0, 0, 1], [1, 0, 0], [0, 1, 0.001]]"}},
                  "path.orientation: is not a rotation matrix"},
        ErrorCase{"OrientationScaled",
                  {{"[[0, 0, 1], [1, 0, 0], [0, 1, 0]]", "[[0, 0, 2], [2, 0, 0], [0, 2, 0]]"}},
                  "path.orientation: is not a rotation matrix"},
        ErrorCase{"OrientationIsAReflection",
                  {{"[[0, 0, 1], [1, 0, 0], [0, 1, 0]]", "[[0, 0, 1], [1, 0, 0], [0, -1, 0]]"}},
                  "path.orientation: is not a rotation matrix (|R^T R - I| = 0, det = -1"},
        // q0 against the chain.
        ErrorCase{"Q0TooShort",
                  {{"1.57, 0.0, 0.0, 0.0]", "1.57, 0.0, 0.0]"}},
                  "q0: expected 9 values, one per joint of the chain base_link -> link_ee "
                  "(joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7, joint_pitch, "
                  "joint_yaw), got 8"},
        ErrorCase{"Q0OutsideLimits",
                  {{"1.31, 0.0, 1.57", "3.0, 0.0, 1.57"}},
                  "q0[3] (joint_4): 3 is outside the joint limits [-2.66, 2.66]"},
        ErrorCase{"Q0ToolOutsideLimits",
                  {{"1.57, 0.0, 0.0, 0.0]", "1.57, 0.0, 0.0, -1.6]"}},
                  "q0[8] (joint_yaw): -1.6 is outside the joint limits [-1.570796327, "
                  "1.570796327]"},
        // Links and files.
        ErrorCase{"UrdfMissing",
                  {{"urdf: " + DataPath("urdf/kc1.urdf"), "urdf: nothere.urdf"}},
                  "chain.urdf: cannot open URDF file"},
        ErrorCase{"TipNotInUrdf",
                  {{"tip: link_ee", "tip: link_eee"}},
                  "chain: " + DataPath("urdf/kc1.urdf") + ": no link named 'link_eee'"},
        ErrorCase{"BaseNotAboveTip",
                  {{"base: base_link", "base: link_ee"}, {"tip: link_ee", "tip: base_link"}},
                  "chain: " + DataPath("urdf/kc1.urdf") +
                      ": link 'base_link' is not below link 'link_ee'"},
        ErrorCase{"ShaftFromNotOnChain",
                  {{"shaft_from: interface_link", "shaft_from: grasp_link"}},
                  "rcm.shaft_from: link 'grasp_link' is not on the chain 'base_link' -> 'link_ee'"},
        ErrorCase{"ShaftToNotOnChain",
                  {{"tip: link_ee", "tip: pitch_link"},
                   {"shaft_to: pitch_link", "shaft_to: yaw_link"},
                   {"0.0, 0.0, 0.0]", "0.0, 0.0]"}},
                  "rcm.shaft_to: link 'yaw_link' is not on the chain 'base_link' -> 'pitch_link'"},
        ErrorCase{
            "ShaftReversed",
            {{"shaft_from: interface_link", "shaft_from: pitch_link"},
             {"shaft_to: pitch_link", "shaft_to: interface_link"}},
            "rcm.shaft_to: link 'interface_link' must come after rcm.shaft_from 'pitch_link'"},
        // Solver settings failing SolverSettings::Validate().
        ErrorCase{"DampingZero",
                  {{"K_d1: 1.0e-5", "K_d1: 0"}},
                  "solver.gains.K_d1 must be a finite number > 0"},
        ErrorCase{"NegativeWeight",
                  {{"K_t1: 1.0", "K_t1: -1"}},
                  "solver.gains.K_t1 must be a finite number >= 0"},
        ErrorCase{"DtZero", {{"dt: 1.0", "dt: 0"}}, "solver.dt must be a finite number > 0"},
        ErrorCase{"SmallNegativeError",
                  {{"  dt: 1.0\n", "  dt: 1.0\n  max_error: -1.0e-5\n"}},
                  "solver.max_error must be a finite number > 0 (got -1e-05)"},
        ErrorCase{"MaxStepZero",
                  {{"  dt: 1.0\n", "  dt: 1.0\n  max_step: 0\n"}},
                  "solver.max_step must be a finite number > 0"},
        ErrorCase{"MaxIterationsZero",
                  {{"max_iterations: 10000", "max_iterations: 0"}},
                  "solver.max_iterations must be >= 1"}),
    [](const ::testing::TestParamInfo<ErrorCase>& param) { return param.param.name; });

// ---- The stack keys: tasks, constraints, rcm.motion (docs/scenarios.md) ----

TEST_F(ScenarioFileTest, StackKeysLoad) {
  const std::string file =
      Write("case.yaml", Edit({{"  shaft_to: pitch_link\n",
                                "  shaft_to: pitch_link\n"
                                "  motion: {amplitude: [0, 0, 0.005], period: 25}\n"}}) +
                             "tasks:\n"
                             "  - [rcm]\n"
                             "  - [{type: pose, weight: 2}]\n"
                             "  - [manipulability]\n"
                             "constraints:\n"
                             "  - {type: distance, frame: link_ee, plane: {point: [0, 0, 0.2], "
                             "normal: [0, 0, 1]}, min: 0.002, damper: 0.25}\n"
                             "  - {type: distance, segment: [interface_link, pitch_link], sphere: "
                             "{center: [0.5, 0, 0.3], radius: 0.01}}\n");
  const Scenario s = LoadScenario(file);
  ASSERT_EQ(s.tasks.size(), 3u);
  EXPECT_EQ(s.tasks[1][0].type, "pose");
  EXPECT_EQ(s.tasks[1][0].weight, 2.0);
  EXPECT_EQ(s.tasks[2][0].weight, 1.0);  // default weight
  ASSERT_EQ(s.constraints.size(), 2u);
  EXPECT_EQ(s.constraints[0].frame, "link_ee");
  EXPECT_TRUE(s.constraints[0].plane.has_value());
  EXPECT_EQ(s.constraints[0].min, 0.002);
  EXPECT_EQ(s.constraints[0].damper, 0.25);
  EXPECT_EQ(s.constraints[1].segment_end, "pitch_link");
  EXPECT_TRUE(s.constraints[1].sphere.has_value());
  EXPECT_EQ(s.constraints[1].min, 0.0);     // default min
  EXPECT_EQ(s.constraints[1].damper, 0.5);  // default damper
  ASSERT_TRUE(s.rcm && s.rcm->motion);
  EXPECT_EQ(s.rcm->motion->period, 25.0);
  EXPECT_TRUE(s.rcm->TrocarAt(0).isApprox(s.rcm->trocar));
  EXPECT_NEAR((s.rcm->TrocarAt(6) - s.rcm->trocar).z(), 0.005 * std::sin(2.0 * M_PI * 6 / 25),
              1e-15);
}

// Each bad entry gives an InputError naming the file and the entry.
// K_t1 = 0 without an RCM leaves nothing out; a tasks: stack without the
// pose task needs no K_t2.
TEST_F(ScenarioFileTest, ZeroWeightsOfTasksThatAreNotInTheStackAreAccepted) {
  const std::string rcm_block =
      "rcm:\n  trocar: [0.406, -0.024, 0.415]\n  shaft_from: interface_link\n"
      "  shaft_to: pitch_link\n";
  EXPECT_NO_THROW(LoadScenario(Write("a.yaml", Edit({{rcm_block, ""}, {"K_t1: 1.0", "K_t1: 0"}}))));
  EXPECT_NO_THROW(LoadScenario(Write("b.yaml", Edit({{"K_t1: 1.0", "K_t1: 1.0\n    K_t2: 0"}}) +
                                                   "tasks:\n  - [rcm]\n  - [manipulability]\n")));
}

TEST_F(ScenarioFileTest, StackKeysBadInputNameTheFileAndEntry) {
  const std::string base = BaseYaml();
  const std::string file = (dir_ / "case.yaml").string() + ": ";
  const std::string plane = "plane: {point: [0, 0, 0.2], normal: [0, 0, 1]}";
  const struct {
    std::string yaml;
    std::string message;
  } cases[] = {
      {base + "tasks:\n  - [rcm]\n  - [frobnicate]\n",
       "tasks[1][0]: unknown task type 'frobnicate' (known: rcm, pose, position, axis, "
       "manipulability,"},
      {base + "constraints:\n  - pose\n",
       "constraints[0]: 'pose' is not an inequality; constraints are inequalities"},
      {base + "constraints:\n  - {type: distance, " + plane + "}\n",
       "constraints[0]: a distance needs frame: LINK or segment: [LINK, LINK]"},
      {base + "constraints:\n  - {type: distance, frame: link_ee, " + plane +
           ", sphere: {center: [0, 0, 0], radius: 0.1}}\n",
       "constraints[0]: distance: give exactly one of sphere and plane"},
      {base + "constraints:\n  - {type: distance, frame: link_ee}\n",
       "constraints[0]: distance: give exactly one of sphere and plane"},
      {base + "tasks:\n  - [rcm]\n  - []\n", "tasks[1]: expected a non-empty list of tasks"},
      // A mapping without type (this was an internal error naming no file).
      {base + "tasks:\n  - [rcm]\n  - [{weight: 2}]\n", "tasks[1][0].type: missing required key"},
      {base + "tasks:\n  - [rcm]\n  - [{}]\n", "tasks[1][0].type: missing required key"},
      {base + "constraints:\n  - {frame: link_ee, " + plane + "}\n",
       "constraints[0].type: missing required key"},
      {base + "tasks:\n  - [manipulability]\n  - [rcm, pose]\n",
       "tasks[1][0]: 'rcm' is below an objective (manipulability)"},
      // A posture above a task (a helper's sweep: hqp, hqp3 and nsp stalled
      // every point of [[rcm], [posture], [pose]] with the pose 5 cm off).
      {base + "tasks:\n  - [rcm]\n  - [{type: posture, reference: [0, 0, 0, 1, 0, 1, 0, 0, 0]}]\n"
              "  - [pose]\n",
       "tasks[2][0]: 'pose' is below a posture, which sets every joint: it would get nothing"},
      {base + "tasks:\n  - [rcm]\n  - [{type: pose, weight: 0}]\n",
       "tasks[1][0].weight: must be a finite number > 0"},
      {base + "constraints:\n  - {type: distance, frame: link_ee, " + plane + ", damper: 2}\n",
       "constraints[0].damper: must be in (0, 1]"},
      {base + "constraints:\n  - {type: distance, frame: no_such_link, " + plane + "}\n",
       "constraints[0]: distance.frame: link 'no_such_link' is not on the chain"},
      {base + "constraints:\n  - {type: distance, frame: link_ee, plane: {point: [0, 0, 0.2], "
              "normal: [0, 0, 0]}}\n",
       "constraints[0]: distance.plane.normal: must be a finite non-zero vector"},
      // A key another task type reads would be ignored: refused.
      {base + "tasks:\n  - [rcm]\n  - [{type: position, frame: link_ee}]\n",
       "tasks[1][0].frame: does not apply to a 'position' task (its keys: type, weight)"},
      {base + "tasks:\n  - [{type: rcm, reference: [0, 0]}]\n  - [pose]\n",
       "tasks[0][0].reference: does not apply to a 'rcm' task"},
      {base + "constraints:\n  - {type: distance, frame: link_ee, " + plane +
           ", axis: [0, 0, 1]}\n",
       "constraints[0].axis: does not apply to a 'distance' task (its keys: type, weight, damper, "
       "frame, segment, sphere, plane, min)"},
      // The same parameterless task twice; a segment from a link to itself.
      {base + "tasks:\n  - [rcm]\n  - [rcm, position]\n",
       "tasks[1][0]: the same 'rcm' task as tasks[0][0] (the same fields)"},
      {base + "tasks:\n  - [rcm]\n  - [{type: axis}, {type: axis, axis: [0, 0, 1]}]\n",
       "tasks[1][1]: the same 'axis' task as tasks[1][0] (the same fields)"},
      // The same axis and plane normal given at another length or, for the
      // axis, flipped (a helper's sweep).
      {base + "tasks:\n  - [rcm]\n  - [{type: axis}, {type: axis, axis: [0, 0, 2]}]\n",
       "tasks[1][1]: the same 'axis' task as tasks[1][0] (the same fields)"},
      {base + "tasks:\n  - [rcm]\n  - [{type: axis}, {type: axis, axis: [0, 0, -1]}]\n",
       "tasks[1][1]: the same 'axis' task as tasks[1][0] (the same fields)"},
      {base + "constraints:\n  - {type: distance, frame: link_ee, " + plane +
           "}\n  - {type: distance, frame: link_ee, plane: {point: [0, 0, 0.2], normal: [0, 0, "
           "2]}}\n",
       "constraints[1]: the same 'distance' task as constraints[0] (the same fields)"},
      {base + "constraints:\n  - {type: distance, segment: [link_ee, link_ee], " + plane + "}\n",
       "constraints[0]: distance.segment: both ends are link 'link_ee'"},
      {base + "tasks:\n  - [rcm]\n  - [{type: axis, axis: [0, 0, 0]}]\n",
       "tasks[1][0]: axis: the tool axis must be a finite non-zero vector"},
      // Messages from a helper's sweep: a flat list of tasks, a posture
      // without its reference ("expected 9 joint values, got 0"), a task
      // in constraints that is also in tasks (named a duplicate), a key no
      // task reads (named against every task's keys).
      {base + "tasks:\n  - rcm\n  - pose\n",
       "tasks[0]: expected a level, a list of tasks (tasks is a list of levels: [[rcm], [pose]], "
       "not [rcm, pose])"},
      {base + "tasks:\n  - [rcm]\n  - [posture]\n",
       "tasks[1][0]: posture: missing required key reference"},
      {base + "tasks:\n  - [rcm]\n  - [pose]\nconstraints:\n  - pose\n",
       "constraints[0]: 'pose' is not an inequality"},
      {base + "constraints:\n  - {type: distance, frame: link_ee, " + plane + ", foo: 1}\n",
       "constraints[0].foo: unknown key (a 'distance' task's keys: type, weight, damper, frame, "
       "segment, sphere, plane, min)"},
      // With an RCM, a stack without the rcm task, or a paper task of weight
      // 0, converged every point without it (the RCM 0.15 m off).
      {base + "tasks:\n  - [pose]\n",
       "tasks: no level holds the 'rcm' task, though an RCM is given"},
      {Edit({{"K_t1: 1.0", "K_t1: 0"}}),
       "solver.gains.K_t1: 0 would leave the RCM task out of the paper's stack"},
      {Edit({{"K_t1: 1.0", "K_t2: 0"}}),
       "solver.gains.K_t2: 0 would leave the pose task out of the paper's stack"},
      {Edit({{"  shaft_to: pitch_link\n",
              "  shaft_to: pitch_link\n  motion: {amplitude: [0, 0, 0.005], period: 0}\n"}}),
       "rcm.motion.period: must be > 0 (path points)"},
      {Edit({{"  shaft_to: pitch_link\n",
              "  shaft_to: pitch_link\n  motion: {amplitude: [0, 0, 0.005], period: -25}\n"}}),
       "rcm.motion.period: must be > 0 (path points)"},
  };
  for (const auto& c : cases) {
    EXPECT_THAT(LoadError(c.yaml), HasSubstr(file + c.message)) << c.yaml;
  }
}

}  // namespace
}  // namespace rcmik
