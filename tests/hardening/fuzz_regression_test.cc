// Replays through the fuzz targets' entry points (fuzz/fuzz_inputs.h) every
// input in tests/data/fuzz_regressions/ (saved fuzzer findings, named
// urdf-* or scenario-* after their target) and the seed corpus (data/urdf,
// data/scenarios): each must end normally or in an InputError.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_inputs.h"

namespace rcmik {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> Bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Files in `dir` whose names start with `prefix` (all files if it is empty).
std::vector<fs::path> Inputs(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename().string().rfind(prefix, 0) == 0) {
      files.push_back(entry.path());
    }
  }
  return files;
}

const fs::path kRegressions = fs::path(RCMIK_TEST_DATA_DIR) / "fuzz_regressions";

TEST(FuzzRegressionTest, UrdfFindingsAndSeeds) {
  std::vector<fs::path> files = Inputs(kRegressions, "urdf-");
  const std::vector<fs::path> seeds = Inputs(fs::path(RCMIK_DATA_DIR) / "urdf", "");
  ASSERT_FALSE(seeds.empty());
  files.insert(files.end(), seeds.begin(), seeds.end());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::vector<std::uint8_t> bytes = Bytes(file);
    EXPECT_NO_THROW(fuzz::LoadUrdfInput(bytes.data(), bytes.size()));
  }
}

TEST(FuzzRegressionTest, ScenarioFindingsAndSeeds) {
  std::vector<fs::path> files = Inputs(kRegressions, "scenario-");
  const std::vector<fs::path> seeds = Inputs(fs::path(RCMIK_DATA_DIR) / "scenarios", "");
  ASSERT_FALSE(seeds.empty());
  files.insert(files.end(), seeds.begin(), seeds.end());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::vector<std::uint8_t> bytes = Bytes(file);
    EXPECT_NO_THROW(fuzz::LoadScenarioInput(bytes.data(), bytes.size()));
  }
}

}  // namespace
}  // namespace rcmik
