// The message of the InputError a call throws, for HasSubstr checks on
// error messages (file, key, joint or link named).
#pragma once

#include <exception>
#include <string>

#include "rcmik/kinematics/input_error.h"

namespace rcmik {

// e.what() of the InputError thrown by `call`, or a marker that no HasSubstr
// check matches and that the failure prints: "<did not throw>" or
// "<threw a non-InputError exception: ...>".
template <typename Call>
std::string InputErrorMessage(Call&& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<threw a non-InputError exception: ") + e.what() + ">";
  }
  return "<did not throw>";
}

}  // namespace rcmik
