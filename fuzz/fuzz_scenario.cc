// libFuzzer target: the scenario parser, LoadScenario + InstantiateScenario (fuzz/fuzz_inputs.h).
// Run by tools/run_fuzzers.sh.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rcmik::fuzz::LoadScenarioInput(data, size);
  return 0;
}
