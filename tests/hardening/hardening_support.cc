#include "tests/hardening/hardening_support.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace rcmik::testing {

namespace fs = std::filesystem;

std::string DataFile(const std::string& relative) {
  return std::string(RCMIK_DATA_DIR) + "/" + relative;
}

namespace {
void ReplaceAll(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
}
}  // namespace

std::string ScenarioText(const std::string& name,
                         const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(DataFile("scenarios/" + name + ".yaml"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.empty()) ADD_FAILURE() << "test bug: no scenario " << name;
  ReplaceAll(text, "../urdf/", DataFile("urdf/"));
  ReplaceAll(text, "../paths/", DataFile("paths/"));
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) {
      ADD_FAILURE() << "test bug: '" << from << "' is not in scenario " << name;
      continue;
    }
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string CoincidentShaftUrdf() {
  // base -j1-> l1 ... -j7-> shaft_a =(fixed, no offset)= shaft_b -j8-> tip:
  // eight revolute joints about alternating z and y axes, 0.1 m apart.
  const auto revolute = [](int i, const std::string& parent, const std::string& child) {
    return "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"" + parent +
           "\"/><child link=\"" + child +
           "\"/><origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 " + (i % 2 ? "0 1" : "1 0") +
           "\"/><limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"1\"/></joint>\n";
  };
  std::string urdf = "<robot name=\"coincident_shaft\">\n<link name=\"base\"/>";
  for (int i = 1; i <= 6; ++i) urdf += "<link name=\"l" + std::to_string(i) + "\"/>";
  urdf += "<link name=\"shaft_a\"/><link name=\"shaft_b\"/><link name=\"tip\"/>\n";
  std::string parent = "base";
  for (int i = 1; i <= 6; ++i) {
    urdf += revolute(i, parent, "l" + std::to_string(i));
    parent = "l" + std::to_string(i);
  }
  urdf += revolute(7, parent, "shaft_a");
  urdf +=
      "<joint name=\"j_same\" type=\"fixed\"><parent link=\"shaft_a\"/><child "
      "link=\"shaft_b\"/><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/></joint>\n";
  urdf += revolute(8, "shaft_b", "tip");
  return urdf + "</robot>\n";
}

TempDir::TempDir() {
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  path_ =
      fs::temp_directory_path() / ("rcmik_hardening_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string TempDir::Write(const std::string& name, const std::string& text) const {
  const fs::path file = path_ / name;
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
  return file.string();
}

}  // namespace rcmik::testing
