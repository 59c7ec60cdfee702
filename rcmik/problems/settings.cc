#include "rcmik/problems/settings.h"

#include <cmath>

#include "rcmik/problems/number.h"

namespace rcmik {
namespace {

std::string CheckNonNegative(const char* name, double value, bool strictly_positive = false) {
  if (!std::isfinite(value) || value < 0.0 || (strictly_positive && value == 0.0)) {
    return std::string(name) + " must be a finite number " + (strictly_positive ? "> 0" : ">= 0") +
           " (got " + FormatNumber(value) + ")";
  }
  return {};
}

}  // namespace

const std::array<GainField, 10> kGainFields = {{{"K_t1", &TaskGains::K_t1, false},
                                                {"K_t2", &TaskGains::K_t2, false},
                                                {"K_t3", &TaskGains::K_t3, false},
                                                {"K_r1", &TaskGains::K_r1, false},
                                                {"K_r2", &TaskGains::K_r2, false},
                                                {"K_r3", &TaskGains::K_r3, false},
                                                {"K_d1", &TaskGains::K_d1, true},
                                                {"K_d2", &TaskGains::K_d2, true},
                                                {"K_w1", &TaskGains::K_w1, true},
                                                {"K_w2", &TaskGains::K_w2, true}}};

std::string TaskGains::Validate() const {
  for (const GainField& f : kGainFields) {
    if (std::string message = CheckNonNegative(f.name, this->*f.value, f.positive);
        !message.empty()) {
      return "gains." + message;
    }
  }
  return {};
}

std::string SolverSettings::Validate() const {
  if (std::string message = gains.Validate(); !message.empty()) return message;
  if (std::string m = CheckNonNegative("dt", dt, true); !m.empty()) return m;
  if (std::string m = CheckNonNegative("max_error", max_error, true); !m.empty()) return m;
  if (std::string m = CheckNonNegative("rcm_error_max", rcm_error_max, true); !m.empty()) return m;
  if (std::string m = CheckNonNegative("max_time_ms", max_time_ms, true); !m.empty()) return m;
  if (std::string m = CheckNonNegative("max_step", max_step, true); !m.empty()) return m;
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (manipulability_steps < 0) return "manipulability_steps must be >= 0";
  return {};
}

}  // namespace rcmik
