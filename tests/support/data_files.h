// The files the tests read, from the source tree: the project's data (data/)
// and the tests' own (tests/data/).
#pragma once

#include <string>

namespace rcmik::testing {

// data/scenarios/<name>.yaml, or tests/data/<rest>.yaml for "test/<rest>".
std::string ScenarioFile(const std::string& name);

}  // namespace rcmik::testing
