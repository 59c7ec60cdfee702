#include "rcmik/problems/path.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <system_error>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/problems/number.h"

namespace rcmik {
namespace {

constexpr double kPi = 3.141592653589793;
// Below this norm a CSV quaternion cannot be normalised into a rotation.
constexpr double kMinQuaternionNorm = 1e-9;
constexpr int kCsvColumns = 7;  // x, y, z, qw, qx, qy, qz

void CheckGeneratorInput(const char* what, const Vector3& center, int points,
                         const Matrix3& orientation) {
  if (points < 1) {
    throw InputError(std::string(what) + " path: points must be >= 1 (got " +
                     std::to_string(points) + ")");
  }
  if (!center.allFinite()) throw InputError(std::string(what) + " path: center is not finite");
  if (!orientation.allFinite()) {
    throw InputError(std::string(what) + " path: orientation is not finite");
  }
}

Pose MakePose(const Vector3& p, const Matrix3& R) {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

std::string_view Trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

std::string ToString(PathType type) {
  switch (type) {
    case PathType::kHelix:
      return "helix";
    case PathType::kLissajous:
      return "lissajous";
    case PathType::kCsv:
      return "csv";
  }
  return "unknown";
}

std::vector<Pose> HelixPath(const Vector3& center, double radius, int points,
                            const Matrix3& orientation) {
  CheckGeneratorInput("helix", center, points, orientation);
  if (!std::isfinite(radius)) throw InputError("helix path: radius is not finite");
  std::vector<Pose> path;
  path.reserve(points);
  for (int i = 0; i < points; ++i) {
    // Eq. 22: s = 4 i / N, p = p0 + (A cos 2 pi s, A sin 2 pi s, 0.01 s).
    const double s = 4.0 * i / points;
    const Vector3 offset(radius * std::cos(2.0 * kPi * s), radius * std::sin(2.0 * kPi * s),
                         0.01 * s);
    path.push_back(MakePose(center + offset, orientation));
  }
  return path;
}

std::vector<Pose> LissajousPath(const Vector3& center, const Vector3& amplitudes, int points,
                                const Matrix3& orientation) {
  CheckGeneratorInput("lissajous", center, points, orientation);
  if (!amplitudes.allFinite()) throw InputError("lissajous path: amplitudes are not finite");
  std::vector<Pose> path;
  path.reserve(points);
  for (int i = 0; i < points; ++i) {
    // Eq. 23: s = 10 i / N, p = p0 + (A sin s, B sin(2 s + pi), C (cos 2 s - 1)).
    const double s = 10.0 * i / points;
    const Vector3 offset(amplitudes.x() * std::sin(s), amplitudes.y() * std::sin(2.0 * s + kPi),
                         amplitudes.z() * (std::cos(2.0 * s) - 1.0));
    path.push_back(MakePose(center + offset, orientation));
  }
  return path;
}

std::vector<std::string> CsvLines(std::istream& in, const std::string& file) {
  RequireReadableFile(file, "a CSV file");
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::ios_base::failure& e) {
    throw InputError(file + ": read error (" + e.what() + ")");
  }
  if (in.bad()) throw InputError(file + ": read error");
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\n' && text[i] != '\r') continue;
    lines.push_back(text.substr(start, i - start));
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;  // CRLF
    start = i + 1;
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

std::vector<Pose> CsvPath(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open CSV path file");

  std::vector<Pose> path;
  const std::vector<std::string> lines = CsvLines(in, file);
  bool seen_content = false;
  std::string header;  // the first content line, if taken as a header
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_number = static_cast<int>(i) + 1;
    const std::string_view content = Trim(lines[i]);
    if (content.empty() || content.front() == '#') continue;
    const std::string where = file + ":" + std::to_string(line_number) + ": ";
    const std::vector<std::string_view> fields = SplitFields(content);

    double values[kCsvColumns];
    // The first content line is a header if none of its fields is a number.
    if (!seen_content) {
      seen_content = true;
      const bool any_number = std::any_of(fields.begin(), fields.end(), [](std::string_view f) {
        double unused;
        return ParseNumber(f, unused);
      });
      if (!any_number) {
        header = std::string(content);
        continue;
      }
    }
    if (static_cast<int>(fields.size()) != kCsvColumns) {
      throw InputError(where + "expected " + std::to_string(kCsvColumns) +
                       " columns (x,y,z,qw,qx,qy,qz), got " + std::to_string(fields.size()));
    }
    static constexpr const char* kNames[kCsvColumns] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
    for (int c = 0; c < kCsvColumns; ++c) {
      const std::string column = "column " + std::to_string(c + 1) + " (" + kNames[c] + "): ";
      if (!ParseNumber(fields[c], values[c])) {
        throw InputError(where + column + "expected a number, got '" + std::string(fields[c]) +
                         "'");
      }
      if (!std::isfinite(values[c])) {
        throw InputError(where + column + "value is not finite ('" + std::string(fields[c]) + "')");
      }
    }
    Eigen::Quaterniond q(values[3], values[4], values[5], values[6]);
    // Scaled by its largest entry first: the norm of finite entries can
    // overflow (1.5e308 twice: 2.1e308), and the quaternion divided by an
    // infinite norm became the identity.
    const double scale = q.coeffs().cwiseAbs().maxCoeff();
    if (scale > 0.0) q.coeffs() /= scale;
    const double norm = scale * q.coeffs().norm();
    if (!(norm >= kMinQuaternionNorm)) {
      throw InputError(where + "the quaternion (qw,qx,qy,qz) has norm " + FormatNumber(norm) +
                       ", below " + FormatNumber(kMinQuaternionNorm) + ": no rotation");
    }
    q.normalize();
    path.push_back(MakePose(Vector3(values[0], values[1], values[2]), q.toRotationMatrix()));
  }
  if (path.empty()) {
    // A file whose only line has no comma-separated number (another
    // separator, say) was read as a header: say so.
    throw InputError(file + ": the CSV path has no poses" +
                     (header.empty() ? std::string()
                                     : " (its one line, '" + header.substr(0, 60) +
                                           "', has no comma-separated number and was read as "
                                           "the header x,y,z,qw,qx,qy,qz)"));
  }
  return path;
}

std::vector<Pose> MakePath(const PathSpec& spec, int points_override) {
  if (points_override < 0) {
    throw InputError("points override must be >= 0 (got " + std::to_string(points_override) + ")");
  }
  const int points = points_override > 0 ? points_override : spec.points;
  switch (spec.type) {
    case PathType::kHelix:
      return HelixPath(spec.center, spec.radius, points, spec.orientation);
    case PathType::kLissajous:
      return LissajousPath(spec.center, spec.amplitudes, points, spec.orientation);
    case PathType::kCsv: {
      if (spec.file.empty()) throw InputError("csv path: no file given");
      std::vector<Pose> path = CsvPath(spec.file);
      if (points_override > 0 && points_override < static_cast<int>(path.size())) {
        path.resize(points_override);
      }
      return path;
    }
  }
  throw InputError("unknown path type");
}

}  // namespace rcmik
