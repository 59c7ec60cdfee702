// Paths: eq. 22 (helix) and eq. 23 (Lissajous) at indices whose values are
// written out by hand below, and the CSV reader with every error it reports.
#include "rcmik/problems/path.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rcmik/kinematics/input_error.h"
#include "tests/support/input_error_message.h"

namespace rcmik {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Closed-form values are reproduced to rounding.
constexpr double kTolerance = 1e-12;
// The CSV stores 17 significant digits: the helix back to a few ulps.
constexpr double kCsvTolerance = 1e-14;

// Constants typed in by hand (not computed by the code under test).
constexpr double kCos72 = 0.30901699437494745;    // cos(2 pi 0.2)
constexpr double kSin72 = 0.95105651629515353;    // sin(2 pi 0.2)
constexpr double kCos144 = -0.80901699437494734;  // cos(2 pi 0.4)
constexpr double kSin144 = 0.58778525229247325;   // sin(2 pi 0.4)
constexpr double kSin05 = 0.47942553860420301;
constexpr double kSin1 = 0.84147098480789651;
constexpr double kCos1 = 0.54030230586813977;
constexpr double kSin2 = 0.90929742682568170;
constexpr double kSin4 = -0.75680249530792825;
constexpr double kCos4 = -0.65364362086361194;

const Vector3 kKc2Center(0.476, -0.025, 0.264);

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

void ExpectPosition(const Pose& X, const Vector3& expected, double tolerance = kTolerance) {
  EXPECT_NEAR(X.translation().x(), expected.x(), tolerance);
  EXPECT_NEAR(X.translation().y(), expected.y(), tolerance);
  EXPECT_NEAR(X.translation().z(), expected.z(), tolerance);
}

void ExpectRotation(const Pose& X, const Matrix3& expected, double tolerance = kTolerance) {
  EXPECT_LT((X.linear() - expected).cwiseAbs().maxCoeff(), tolerance)
      << "got\n"
      << X.linear() << "\nexpected\n"
      << expected;
}

// A fresh directory per test (tests may run in parallel processes).
class CsvPathTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rcmik_path_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string file = (dir_ / name).string();
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

  std::string CsvError(const std::string& text) {
    const std::string file = Write("bad.csv", text);
    return InputErrorMessage([&] { CsvPath(file); });
  }

  fs::path dir_;
};

TEST(PathTypeTest, ToStringGivesTheScenarioFileSpelling) {
  EXPECT_EQ(ToString(PathType::kHelix), "helix");
  EXPECT_EQ(ToString(PathType::kLissajous), "lissajous");
  EXPECT_EQ(ToString(PathType::kCsv), "csv");
}

TEST(HelixPathTest, MatchesEquation22AtHandComputedIndices) {
  const double A = 0.035;
  const std::vector<Pose> path = HelixPath(kKc2Center, A, 100, RUp());
  ASSERT_EQ(path.size(), 100u);
  // i = 0: s = 0.
  ExpectPosition(path[0], kKc2Center + Vector3(A, 0.0, 0.0));
  // i = 5: s = 0.2, 2 pi s = 72 deg.
  ExpectPosition(path[5], kKc2Center + Vector3(A * kCos72, A * kSin72, 0.002));
  // i = 10: s = 0.4, 2 pi s = 144 deg.
  ExpectPosition(path[10], kKc2Center + Vector3(A * kCos144, A * kSin144, 0.004));
  // i = 25, 50: s = 1, 2 (full turns).
  ExpectPosition(path[25], kKc2Center + Vector3(A, 0.0, 0.01));
  ExpectPosition(path[50], kKc2Center + Vector3(A, 0.0, 0.02));
  // i = 99 (the last point, s = 3.96, not s = 4): 2 pi s = -14.4 deg mod 360.
  // cos(0.08 pi) and sin(0.08 pi), typed in.
  const double c = 0.96858316112863108, s = 0.24868988716485479;
  ExpectPosition(path[99], kKc2Center + Vector3(A * c, -A * s, 0.0396));
  for (const Pose& X : path) ExpectRotation(X, RUp());
}

TEST(HelixPathTest, PointsSetTheSamplingNotTheNumberOfTurns) {
  const std::vector<Pose> path = HelixPath(Vector3::Zero(), 1.0, 10, RDown());
  ASSERT_EQ(path.size(), 10u);
  // N = 10: i = 1 is s = 0.4.
  ExpectPosition(path[1], Vector3(kCos144, kSin144, 0.004));
  ExpectPosition(path[5], Vector3(1.0, 0.0, 0.02));  // s = 2
  ExpectRotation(path[3], RDown());
}

TEST(HelixPathTest, RejectsBadInput) {
  EXPECT_THAT(InputErrorMessage([] { HelixPath(Vector3::Zero(), 0.035, 0, RUp()); }),
              HasSubstr("helix path: points must be >= 1 (got 0)"));
  EXPECT_THAT(InputErrorMessage([] { HelixPath(Vector3(0, std::nan(""), 0), 0.035, 10, RUp()); }),
              HasSubstr("helix path: center is not finite"));
  EXPECT_THAT(InputErrorMessage([] { HelixPath(Vector3::Zero(), HUGE_VAL, 10, RUp()); }),
              HasSubstr("helix path: radius is not finite"));
}

TEST(LissajousPathTest, MatchesEquation23AtHandComputedIndices) {
  const Vector3 abc(0.04, 0.04, 0.02);
  const Vector3 p0(0.468, -0.024, 0.279);
  const std::vector<Pose> path = LissajousPath(p0, abc, 100, RUp());
  ASSERT_EQ(path.size(), 100u);
  // i = 0: s = 0: sin(pi) = 0, cos 0 - 1 = 0.
  ExpectPosition(path[0], p0);
  // i = 5: s = 0.5: (A sin 0.5, -B sin 1, C (cos 1 - 1)).
  ExpectPosition(path[5], p0 + Vector3(0.04 * kSin05, -0.04 * kSin1, 0.02 * (kCos1 - 1.0)));
  // i = 10: s = 1: (A sin 1, -B sin 2, C (cos 2 - 1)); cos 2 = 1 - 2 sin^2 1.
  const double cos2 = 1.0 - 2.0 * kSin1 * kSin1;
  ExpectPosition(path[10], p0 + Vector3(0.04 * kSin1, -0.04 * kSin2, 0.02 * (cos2 - 1.0)));
  // i = 20: s = 2: (A sin 2, -B sin 4, C (cos 4 - 1)).
  ExpectPosition(path[20], p0 + Vector3(0.04 * kSin2, -0.04 * kSin4, 0.02 * (kCos4 - 1.0)));
  for (const Pose& X : path) ExpectRotation(X, RUp());
}

TEST(LissajousPathTest, RejectsBadInput) {
  EXPECT_THAT(InputErrorMessage(
                  [] { LissajousPath(Vector3::Zero(), Vector3(0.04, 0.04, 0.02), -3, RUp()); }),
              HasSubstr("lissajous path: points must be >= 1 (got -3)"));
  EXPECT_THAT(InputErrorMessage([] {
                LissajousPath(Vector3::Zero(), Vector3(0.04, std::nan(""), 0.02), 10, RUp());
              }),
              HasSubstr("lissajous path: amplitudes are not finite"));
}

TEST(MakePathTest, DispatchesOnTheTypeAndOverridesThePointCount) {
  PathSpec spec;
  spec.type = PathType::kHelix;
  spec.center = kKc2Center;
  spec.radius = 0.035;
  spec.points = 100;
  spec.orientation = RUp();
  EXPECT_EQ(MakePath(spec).size(), 100u);
  const std::vector<Pose> coarse = MakePath(spec, 10);
  ASSERT_EQ(coarse.size(), 10u);
  ExpectPosition(coarse[1], kKc2Center + Vector3(0.035 * kCos144, 0.035 * kSin144, 0.004));

  spec.type = PathType::kLissajous;
  spec.amplitudes = Vector3(0.04, 0.04, 0.02);
  const std::vector<Pose> lissajous = MakePath(spec);
  ASSERT_EQ(lissajous.size(), 100u);
  ExpectPosition(lissajous[10],
                 kKc2Center + Vector3(0.04 * kSin1, -0.04 * kSin2, 0.02 * (-2.0 * kSin1 * kSin1)));

  EXPECT_THAT(InputErrorMessage([&] { MakePath(spec, -1); }),
              HasSubstr("points override must be >= 0 (got -1)"));
  spec.type = PathType::kCsv;
  spec.file.clear();
  EXPECT_THAT(InputErrorMessage([&] { MakePath(spec); }), HasSubstr("csv path: no file given"));
}

TEST_F(CsvPathTest, ReadsRowsWithHeaderCommentsBlankLinesAndCrLf) {
  const std::string file =
      Write("ok.csv",
            "# a comment\r\n"
            "x, y, z, qw, qx, qy, qz\r\n"
            "\r\n"
            "0.1,0.2,0.3,1,0,0,0\r\n"
            "   \n"
            " -1.5 , +2e-3 ,4, 0.70710678118654752, -0.70710678118654752, 0, 0\n"
            "# another comment\n"
            "0,0,0,2,0,0,0");  // no final newline; quaternion not unit
  const std::vector<Pose> path = CsvPath(file);
  ASSERT_EQ(path.size(), 3u);
  ExpectPosition(path[0], Vector3(0.1, 0.2, 0.3));
  ExpectRotation(path[0], Matrix3::Identity());
  ExpectPosition(path[1], Vector3(-1.5, 0.002, 4.0));
  ExpectRotation(path[1], RUp());
  ExpectRotation(path[2], Matrix3::Identity());  // normalised on load
}

// A spreadsheet's UTF-8 export begins with a byte order mark: it is not
// part of the first field, with a header or without (it made the first
// number "\xEF\xBB\xBF0.1", not a number).
TEST_F(CsvPathTest, AByteOrderMarkIsNotPartOfTheFirstField) {
  for (const std::string header : {"", "x,y,z,qw,qx,qy,qz\n"}) {
    const std::vector<Pose> path =
        CsvPath(Write("bom.csv", "\xEF\xBB\xBF" + header + "0.1,0.2,0.3,1,0,0,0\n"));
    ASSERT_EQ(path.size(), 1u) << header;
    ExpectPosition(path[0], Vector3(0.1, 0.2, 0.3));
  }
}

// Old Mac line ends (a lone CR) separate lines too (the file read as one
// line of 14 columns).
TEST_F(CsvPathTest, CarriageReturnsAloneEndLines) {
  const std::vector<Pose> path =
      CsvPath(Write("cr.csv", "x,y,z,qw,qx,qy,qz\r0.1,0.2,0.3,1,0,0,0\r0.4,0.5,0.6,1,0,0,0"));
  ASSERT_EQ(path.size(), 2u);
  ExpectPosition(path[1], Vector3(0.4, 0.5, 0.6));
  EXPECT_THAT(InputErrorMessage([&] { CsvPath(Write("bad.csv", "1,2,3,1,0,0,0\r1,2\r")); }),
              HasSubstr("bad.csv:2: "));
}

// A directory opens as a stream on Linux and threw std::ios_base::failure
// at the first read ("internal error", exit 1); now an InputError naming it.
TEST_F(CsvPathTest, ADirectoryIsAnInputErrorNamingIt) {
  const std::string directory = dir_.string();
  EXPECT_THAT(InputErrorMessage([&] { CsvPath(directory); }),
              HasSubstr(directory + ": is a directory, not a CSV file"));
  // A device reads forever (/dev/zero: bad_alloc, or `ik --targets` hung).
  EXPECT_THAT(InputErrorMessage([&] { CsvPath("/dev/zero"); }),
              HasSubstr("/dev/zero: is a device, not a CSV file"));
}

TEST_F(CsvPathTest, TheHeaderIsOptional) {
  const std::string file = Write("ok.csv", "1,2,3,0,0,0,1\n4,5,6,0,0,0,-1\n");
  const std::vector<Pose> path = CsvPath(file);
  ASSERT_EQ(path.size(), 2u);
  ExpectPosition(path[1], Vector3(4, 5, 6));
  // q = (0, 0, 0, +-1): 180 deg about z.
  ExpectRotation(path[0], Vector3(-1, -1, 1).asDiagonal().toDenseMatrix());
}

TEST_F(CsvPathTest, ErrorsNameTheFileAndTheLine) {
  EXPECT_THAT(CsvError("x,y,z,qw,qx,qy,qz\n1,2,3,1,0,0,0\n1,2,3,1,0,0\n"),
              AllOf(HasSubstr("bad.csv:3: "), HasSubstr("expected 7 columns"), HasSubstr("got 6")));
  EXPECT_THAT(CsvError("1,2,3,1,0,0,0,9\n"),
              AllOf(HasSubstr("bad.csv:1: "), HasSubstr("expected 7 columns"), HasSubstr("got 8")));
  EXPECT_THAT(CsvError("1,2,3,1,0,0,0\n\n1,2,abc,1,0,0,0\n"),
              HasSubstr("bad.csv:3: column 3 (z): expected a number, got 'abc'"));
  EXPECT_THAT(CsvError("1,2,3,1,0,0,0\n1,2,3,1,,0,0\n"),
              HasSubstr("bad.csv:2: column 5 (qx): expected a number, got ''"));
  EXPECT_THAT(CsvError("1,2,3,1,0,0,0\n1.0.0,2,3,1,0,0,0\n"),
              HasSubstr("bad.csv:2: column 1 (x): expected a number, got '1.0.0'"));
  // A first line with a number in it is data, not a header.
  EXPECT_THAT(CsvError("x,2,3,1,0,0,0\n"),
              HasSubstr("bad.csv:1: column 1 (x): expected a number, got 'x'"));
  EXPECT_THAT(CsvError("1,nan,3,1,0,0,0\n"),
              HasSubstr("bad.csv:1: column 2 (y): value is not finite ('nan')"));
  EXPECT_THAT(CsvError("1,2,3,1,0,0,-inf\n"),
              HasSubstr("bad.csv:1: column 7 (qz): value is not finite ('-inf')"));
  EXPECT_THAT(CsvError("1,2,1e999,1,0,0,0\n"),
              HasSubstr("bad.csv:1: column 3 (z): value is not finite ('1e999')"));
  EXPECT_THAT(CsvError("# header next\nx,y,z,qw,qx,qy,qz\n1,2,3,0,0,0,0\n"),
              HasSubstr("bad.csv:3: the quaternion (qw,qx,qy,qz) has norm 0, below 1e-09"));
  EXPECT_THAT(CsvError("1,2,3,1e-300,0,0,0\n"),
              HasSubstr("bad.csv:1: the quaternion (qw,qx,qy,qz) has norm 1e-300, below 1e-09"));
}

// A quaternion is normalised without overflow: (1e300, 1e300, 0, 0) is 90 deg
// about x (its plain norm overflowed and the pose became the identity), and
// so is (1.5e308, 1.5e308, 0, 0), whose norm (2.1e308) is not a double at all.
TEST_F(CsvPathTest, HugeQuaternionsKeepTheirRotation) {
  const std::vector<Pose> path = CsvPath(
      Write("huge.csv", "1,2,3,1e300,1e300,0,0\n1,2,3,0,0,1e200,0\n1,2,3,1.5e308,1.5e308,0,0\n"));
  ASSERT_EQ(path.size(), 3u);
  ExpectRotation(path[0], Eigen::AngleAxisd(M_PI / 2, Vector3::UnitX()).toRotationMatrix());
  ExpectRotation(path[1], Eigen::AngleAxisd(M_PI, Vector3::UnitY()).toRotationMatrix());
  ExpectRotation(path[2], Eigen::AngleAxisd(M_PI / 2, Vector3::UnitX()).toRotationMatrix());
}

TEST_F(CsvPathTest, AFileWithoutPosesIsAnError) {
  EXPECT_THAT(CsvError(""), HasSubstr("bad.csv: the CSV path has no poses"));
  // Another separator: the one line reads as a header, and the message says so.
  EXPECT_THAT(CsvError("0.4;0;0.3;1;0;0;0\n"),
              HasSubstr("bad.csv: the CSV path has no poses (its one line, '0.4;0;0.3;1;0;0;0', "
                        "has no comma-separated number"));
  EXPECT_THAT(CsvError("x,y,z,qw,qx,qy,qz\n\n# nothing\n"),
              HasSubstr("bad.csv: the CSV path has no poses"));
  const std::string missing = (dir_ / "missing.csv").string();
  EXPECT_THAT(InputErrorMessage([&] { CsvPath(missing); }),
              HasSubstr(missing + ": cannot open CSV path file"));
}

TEST_F(CsvPathTest, MakePathKeepsTheFirstPosesOnOverride) {
  PathSpec spec;
  spec.type = PathType::kCsv;
  spec.file = Write("three.csv", "1,0,0,1,0,0,0\n2,0,0,1,0,0,0\n3,0,0,1,0,0,0\n");
  EXPECT_EQ(MakePath(spec).size(), 3u);
  const std::vector<Pose> two = MakePath(spec, 2);
  ASSERT_EQ(two.size(), 2u);
  ExpectPosition(two[1], Vector3(2, 0, 0));
  EXPECT_EQ(MakePath(spec, 10).size(), 3u);  // more than the file has: all of it
}

TEST(ExamplePathTest, IsTheFirstTenPosesOfTheKc2Helix) {
  const std::vector<Pose> csv = CsvPath(std::string(RCMIK_DATA_DIR) + "/paths/example_path.csv");
  const std::vector<Pose> helix = HelixPath(kKc2Center, 0.035, 100, RUp());
  ASSERT_EQ(csv.size(), 10u);
  for (std::size_t i = 0; i < csv.size(); ++i) {
    SCOPED_TRACE("pose " + std::to_string(i));
    ExpectPosition(csv[i], helix[i].translation(), kCsvTolerance);
    ExpectRotation(csv[i], RUp(), kCsvTolerance);
  }
  // Hand check of one row: i = 5 is s = 0.2.
  ExpectPosition(csv[5], kKc2Center + Vector3(0.035 * kCos72, 0.035 * kSin72, 0.002),
                 kCsvTolerance);
}

}  // namespace
}  // namespace rcmik
