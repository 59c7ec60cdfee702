# libFuzzer targets (issue 6, docs/reliability.md "Fuzzing"): the URDF loader
# and the scenario parser. Built only with RCMIK_BUILD_FUZZERS=ON and clang;
# the root CMakeLists.txt then instruments the whole library
# (-fsanitize=fuzzer-no-link,address,undefined). tools/run_fuzzers.sh builds
# and runs them.
add_library(rcmik_fuzz_inputs STATIC fuzz_inputs.cc)
target_link_libraries(rcmik_fuzz_inputs PUBLIC rcmik::rcmik)
target_compile_definitions(rcmik_fuzz_inputs PRIVATE RCMIK_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
rcmik_set_warnings(rcmik_fuzz_inputs)

foreach(target urdf scenario)
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_link_libraries(fuzz_${target} PRIVATE rcmik_fuzz_inputs)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  rcmik_set_warnings(fuzz_${target})
endforeach()
