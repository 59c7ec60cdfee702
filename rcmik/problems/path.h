// Target paths for the end-effector: a list of poses X_BEd in the base frame.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "rcmik/kinematics/types.h"

namespace rcmik {

enum class PathType { kHelix, kLissajous, kCsv };

// "helix", "lissajous" or "csv": the scenario file's path.type.
std::string ToString(PathType type);

struct PathSpec {
  PathType type = PathType::kHelix;
  Vector3 center = Vector3::Zero();           // p0, m (helix, lissajous)
  double radius = 0.035;                      // A, m (helix)
  Vector3 amplitudes{0.04, 0.04, 0.02};       // (A, B, C), m (lissajous)
  int points = 100;                           // N (helix, lissajous)
  Matrix3 orientation = Matrix3::Identity();  // R_d, constant along the path
  std::string file;                           // csv: absolute path of the pose file
};

// Both generators: i = 0..points-1 (the pose at s = 4 or 10 itself is not
// included). Throw InputError if points < 1 or a value is not finite.
// Eq. 22, four turns: s = 4 i / N, p(i) = p0 + (A cos 2 pi s, A sin 2 pi s, 0.01 s).
std::vector<Pose> HelixPath(const Vector3& center, double radius, int points,
                            const Matrix3& orientation);
// Eq. 23: s = 10 i / N, p(i) = p0 + (A sin s, B sin(2 s + pi), C (cos 2 s - 1)).
std::vector<Pose> LissajousPath(const Vector3& center, const Vector3& amplitudes, int points,
                                const Matrix3& orientation);
// One pose per row: x,y,z,qw,qx,qy,qz (m; unit quaternion, normalised on load).
// An optional header line is skipped, as are blank lines and lines starting
// with '#'. Throws InputError naming the file and line (wrong column count,
// non-number, non-finite value, zero quaternion) or when there is no pose.
std::vector<Pose> CsvPath(const std::string& file);

// The lines of a CSV file, for every CSV reader: split at LF, CRLF or a
// lone CR (old Mac line ends), without the line ends, and without a UTF-8
// byte order mark at the start (a spreadsheet's "CSV UTF-8" export writes
// one, which would otherwise be part of the first field). Line k is
// element k - 1. Throws InputError "<file>: read error" if the stream fails,
// and "<file>: is a directory" for a directory (`file` names the stream's file).
std::vector<std::string> CsvLines(std::istream& in, const std::string& file);

// Builds the path of a spec; `points_override` > 0 replaces N (helix, lissajous)
// or keeps the first N poses (csv).
std::vector<Pose> MakePath(const PathSpec& spec, int points_override = 0);

}  // namespace rcmik
