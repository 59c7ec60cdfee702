#include "cli/arguments.h"

#include <cmath>
#include <string_view>

#include "cli/exit_codes.h"
#include "rcmik/problems/number.h"

namespace rcmik::cli {

std::vector<double> ParseNumberList(const std::string& text, const std::string& option,
                                    int expected_count) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    const std::string where = option + ": value " + std::to_string(values.size() + 1);
    if (item.find_first_not_of(" \t") == std::string::npos) {
      throw UsageError(where + " is empty");
    }
    const std::size_t first = item.find_first_not_of(" \t");
    const std::size_t last = item.find_last_not_of(" \t");
    double value = 0.0;
    if (!ParseNumber(std::string_view(item).substr(first, last - first + 1), value)) {
      throw UsageError(where + " ('" + item + "') is not a number");
    }
    if (!std::isfinite(value)) throw UsageError(where + " ('" + item + "') is not finite");
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (expected_count >= 0 && static_cast<int>(values.size()) != expected_count) {
    throw UsageError(option + ": expected " + std::to_string(expected_count) + " values, got " +
                     std::to_string(values.size()));
  }
  return values;
}

Vector3 ParseVector3(const std::string& text, const std::string& option) {
  const std::vector<double> v = ParseNumberList(text, option, 3);
  return Vector3(v[0], v[1], v[2]);
}

}  // namespace rcmik::cli
