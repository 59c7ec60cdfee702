// Bad user input (files, keys, names, sizes) is reported by throwing
// InputError with a message that names the offending file, field, joint or
// link. Numerical failure is never an exception: it is a status in a result.
#pragma once

#include <stdexcept>
#include <string>

namespace rcmik {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rcmik
