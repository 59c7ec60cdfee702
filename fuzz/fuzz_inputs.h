// What the libFuzzer targets feed their input to (fuzz/fuzz_urdf.cc,
// fuzz/fuzz_scenario.cc), shared with the regression test that replays every
// saved finding (tests/hardening/fuzz_regression_test.cc). Bad input must end
// in an InputError, which is swallowed here; anything else (a crash, a
// sanitizer report, any other exception) escapes and is a finding.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rcmik::fuzz {

// The bytes are a URDF text; the chain is base_link -> link_ee (the names of
// the seed URDFs in data/urdf). A chain that loads is then evaluated (forward
// kinematics, tip Jacobian, manipulability and its gradient) at q = 0
// clamped to the limits.
void LoadUrdfInput(const std::uint8_t* data, std::size_t size);

// The bytes are a scenario file. They are written to
// <tmp>/rcmik_fuzz_<pid>/scenarios/input.yaml, next to links urdf/ and paths/
// to data/, so the seeds' relative paths (../urdf/kc2.urdf) resolve. A
// scenario that loads is instantiated with at most 10 path points.
void LoadScenarioInput(const std::uint8_t* data, std::size_t size);

}  // namespace rcmik::fuzz
