# Hardening (issue 6, docs/reliability.md): bad input through the library
# and the command line, hostile inputs to every solver, fuzz regressions and
# a short soak run.
add_library(rcmik_hardening_support STATIC hardening_support.cc)
target_link_libraries(rcmik_hardening_support PUBLIC rcmik::rcmik GTest::gtest)
target_include_directories(rcmik_hardening_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(rcmik_hardening_support PRIVATE RCMIK_DATA_DIR="${RCMIK_DATA_DIR}")
rcmik_set_warnings(rcmik_hardening_support)

rcmik_add_test(input_hardening_test SOURCES input_hardening_test.cc
               LIBS GTest::gmock rcmik_hardening_support)
rcmik_add_test(solver_hostile_test SOURCES solver_hostile_test.cc LIBS rcmik_hardening_support)
rcmik_add_test(cli_exit_code_test SOURCES cli_exit_code_test.cc
               LIBS GTest::gmock rcmik_hardening_support)
target_compile_definitions(cli_exit_code_test PRIVATE RCMIK_CLI="$<TARGET_FILE:rcmik_app>")
add_dependencies(cli_exit_code_test rcmik_app)

rcmik_add_test(fuzz_regression_test SOURCES fuzz_regression_test.cc
               ${PROJECT_SOURCE_DIR}/fuzz/fuzz_inputs.cc)
target_compile_definitions(fuzz_regression_test
                           PRIVATE RCMIK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# The soak program; the suite runs a short version (label "soak"), the full
# 100,000-point run is tools/run_soak.sh.
find_package(nlohmann_json 3 REQUIRED)
add_executable(rcmik_soak soak.cc)
target_link_libraries(rcmik_soak PRIVATE rcmik::rcmik nlohmann_json::nlohmann_json)
target_compile_definitions(rcmik_soak PRIVATE RCMIK_DATA_DIR="${RCMIK_DATA_DIR}")
rcmik_set_warnings(rcmik_soak)
add_test(NAME soak_short COMMAND rcmik_soak --points 2000 --lap 500)
set_tests_properties(soak_short PROPERTIES LABELS soak TIMEOUT 900)
