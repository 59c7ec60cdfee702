// Exit codes of the rcmik command line (documented in README.md).
#pragma once

#include <stdexcept>

namespace rcmik::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternalError = 1,  // a bug: please report it
  kExitUsage = 2,          // bad command line: unknown flag, missing value, non-number, wrong count
  kExitInputFile = 3,      // bad input file: URDF or scenario missing, malformed, unknown link/key
};

// A command-line value that cannot be used; the message names the option.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rcmik::cli
