#include "tests/support/stack_of_types.h"

namespace rcmik::testing {

Stack StackOfTypes(const Model& model, const std::vector<std::vector<std::string>>& types,
                   const std::string& shaft_from, const std::string& shaft_to,
                   const SolverSettings& settings) {
  std::vector<std::vector<TaskSpec>> levels;
  for (const auto& level : types) {
    levels.emplace_back();
    for (const std::string& type : level) {
      TaskSpec spec;
      spec.type = type;
      levels.back().push_back(spec);
    }
  }
  return BuildStack(levels, {}, TaskBuildContext{model, shaft_from, shaft_to}, settings);
}

}  // namespace rcmik::testing
