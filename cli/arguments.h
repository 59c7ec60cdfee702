// Parsing of command-line values, with messages that name the option.
#pragma once

#include <string>
#include <vector>

#include "rcmik/kinematics/types.h"

namespace rcmik::cli {

// "v1,v2,..." -> finite doubles. Throws UsageError naming `option` and the
// offending entry for an empty entry, a non-number or a non-finite value, and
// for a count other than `expected_count` (when >= 0).
std::vector<double> ParseNumberList(const std::string& text, const std::string& option,
                                    int expected_count = -1);

Vector3 ParseVector3(const std::string& text, const std::string& option);

}  // namespace rcmik::cli
