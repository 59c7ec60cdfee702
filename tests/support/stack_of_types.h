// A task stack from type names per level, for tests that vary the levels
// (rcmik/problems/stack.h; every entry with its type's defaults).
#pragma once

#include <string>
#include <vector>

#include "rcmik/kinematics/model.h"
#include "rcmik/problems/stack.h"

namespace rcmik::testing {

// BuildStack of `types` (one list of task type names per level, highest
// first) for `model`, with the shaft links from -> to ("" without an RCM)
// and the gains and tolerances of `settings`. Throws BuildStack's InputError.
Stack StackOfTypes(const Model& model, const std::vector<std::vector<std::string>>& types,
                   const std::string& shaft_from, const std::string& shaft_to,
                   const SolverSettings& settings);

}  // namespace rcmik::testing
