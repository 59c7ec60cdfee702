// Helpers shared by the hardening tests (issue 6): a fresh temporary
// directory per test, scenario files derived from data/scenarios with one
// edit, the InputError message of a call, and a small URDF whose shaft links
// coincide.
#pragma once

#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rcmik/kinematics/input_error.h"
#include "tests/support/input_error_message.h"

namespace rcmik::testing {

// Absolute path of a file under data/ (e.g. "urdf/kc1.urdf").
std::string DataFile(const std::string& relative);

// The text of data/scenarios/<name>.yaml with its relative URDF and CSV
// paths made absolute (so the text can be written anywhere), then each
// `from` (which must occur) replaced by `to`.
std::string ScenarioText(const std::string& name,
                         const std::vector<std::pair<std::string, std::string>>& edits = {});

// A URDF chain base -> tip with eight revolute joints (as many as an NLP
// with an RCM has equality constraints) and two links, shaft_a and shaft_b,
// joined by a fixed joint with a zero offset: a shaft whose two frames
// always coincide.
std::string CoincidentShaftUrdf();

// A directory under the system temp dir, unique to this process and test,
// removed with the object.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Writes `text` to path()/name and returns the file's path.
  std::string Write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

}  // namespace rcmik::testing
