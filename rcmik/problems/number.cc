#include "rcmik/problems/number.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>

namespace rcmik {
namespace {

bool EqualsIgnoringCase(std::string_view text, std::string_view lower) {
  if (text.size() != lower.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c) != lower[i]) return false;
  }
  return true;
}

}  // namespace

bool ParseNumber(std::string_view text, double& value) {
  bool negative = false;
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) {
    negative = text.front() == '-';
    text.remove_prefix(1);
  }
  if (text.empty()) return false;
  if (text.front() == '.' && text.size() == 4) {  // YAML's .inf and .nan (no -.nan)
    if (EqualsIgnoringCase(text, ".inf")) {
      value = negative ? -std::numeric_limits<double>::infinity()
                       : std::numeric_limits<double>::infinity();
      return true;
    }
    if (EqualsIgnoringCase(text, ".nan")) {
      value = std::numeric_limits<double>::quiet_NaN();
      return true;
    }
  }
  // from_chars does not take a sign of its own beyond '-', nor '-' after '+'.
  if (text.front() == '+' || text.front() == '-') return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ptr != end) return false;
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves `value` unspecified on overflow or underflow.
    const double magnitude = std::strtod(std::string(text).c_str(), nullptr);
    value = negative ? -magnitude : magnitude;
    return true;
  }
  if (ec != std::errc()) return false;
  if (negative) value = -value;
  return true;
}

IntegerText ParseInteger(std::string_view text, long long& value) {
  // from_chars takes a '-' but not a '+': one sign, either.
  const bool plus = !text.empty() && text.front() == '+';
  if (plus) text.remove_prefix(1);
  if (text.empty() || text.front() == '+' || (plus && text.front() == '-')) {
    return IntegerText::kNotAnInteger;
  }
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ptr != end) return IntegerText::kNotAnInteger;
  if (ec == std::errc::result_out_of_range) return IntegerText::kOutOfRange;
  return ec == std::errc() ? IntegerText::kInteger : IntegerText::kNotAnInteger;
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string OutsideJointLimits(double value, double lower, double upper) {
  if (value >= lower && value <= upper) return {};
  return FormatNumber(value) + " is outside the joint limits [" + FormatNumber(lower) + ", " +
         FormatNumber(upper) + "]";
}

}  // namespace rcmik
