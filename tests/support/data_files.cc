#include "tests/support/data_files.h"

namespace rcmik::testing {

std::string ScenarioFile(const std::string& name) {
  const std::string tests_prefix = "test/";
  if (name.rfind(tests_prefix, 0) == 0) {
    return std::string(RCMIK_TEST_DATA_DIR) + "/" + name.substr(tests_prefix.size()) + ".yaml";
  }
  return std::string(RCMIK_DATA_DIR) + "/scenarios/" + name + ".yaml";
}

}  // namespace rcmik::testing
