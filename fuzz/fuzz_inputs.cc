#include "fuzz/fuzz_inputs.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "rcmik/kinematics/data.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/kinematics/manipulability.h"
#include "rcmik/problems/scenario.h"

namespace rcmik::fuzz {
namespace {

namespace fs = std::filesystem;

// The per-process directory of LoadScenarioInput, created on first use.
const fs::path& ScenarioFile() {
  static const fs::path file = [] {
    const fs::path root = fs::temp_directory_path() / ("rcmik_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(root / "scenarios");
    for (const char* dir : {"urdf", "paths"}) {
      std::error_code ec;
      fs::remove(root / dir, ec);
      fs::create_directory_symlink(fs::path(RCMIK_DATA_DIR) / dir, root / dir);
    }
    return root / "scenarios" / "input.yaml";
  }();
  return file;
}

}  // namespace

void LoadUrdfInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const Model model = Model::FromUrdfString(xml, "base_link", "link_ee", "fuzz.urdf");
    const int n = model.num_joints();
    const VectorX q =
        VectorX::Zero(n).cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());
    Data kinematics(model);
    ForwardKinematics(model, kinematics, q);
    Matrix6X J(6, n);
    FrameJacobian(model, kinematics, model.tip_frame(), J);
    ManipulabilityWorkspace workspace(n);
    VectorX gradient(n);
    ManipulabilityAndGradient(J, ManipulabilityKind::kFull, workspace, gradient);
  } catch (const InputError&) {
  }
}

void LoadScenarioInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& file = ScenarioFile();
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const Scenario scenario = LoadScenario(file.string());
    InstantiateScenario(scenario, 10);
  } catch (const InputError&) {
  }
}

}  // namespace rcmik::fuzz
