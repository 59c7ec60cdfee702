// The one number and integer parser of scenario files, suite files, CSV paths
// and the command line, and the one format of numbers in their messages.
#pragma once

#include <string>
#include <string_view>

namespace rcmik {

// Parses the whole of `text` as a double, locale independent: an optional
// sign (+ or -), then decimal digits with an optional fraction and exponent
// (std::from_chars' general format, e.g. "1", "-0.5", "2.5e-3"), or the
// spellings inf, infinity and nan (any case) and YAML's .inf, +.inf, -.inf
// and .nan, which give the non-finite values (callers reject them where a
// finite number is needed, with their own message). A literal beyond the
// double range gives +-inf, one below it the nearest denormal or 0. No
// spaces (callers trim), no hexadecimal. Returns false, leaving `value`
// unspecified, if `text` is not such a number.
bool ParseNumber(std::string_view text, double& value);

// How ParseInteger read its text.
enum class IntegerText { kInteger, kNotAnInteger, kOutOfRange };

// Parses the whole of `text` as a decimal integer: an optional sign (+ or
// -), then decimal digits ("010" is 10: no octal, no hexadecimal, no
// exponent, no spaces). kOutOfRange past the 64-bit range (`value` then
// unspecified); the caller checks any narrower range with its own message.
IntegerText ParseInteger(std::string_view text, long long& value);

// `value` for a message: 10 significant digits, exponent where due ("1e-05",
// "0.035"), so that a small value is not printed as 0.000010.
std::string FormatNumber(double value);

// The one message of a joint value outside its limits (a scenario's q0, a
// suite robot's start, an ik seed, a Python seed; each prefixes its place):
// "" if lower <= value <= upper, else "v is outside the joint limits [l, u]".
std::string OutsideJointLimits(double value, double lower, double upper);

}  // namespace rcmik
