# NLP backend tests: the paper's four scenarios per backend, agreement of
# the constrained backends, unreachable targets.
# The backends are created directly (not by name), so the test needs all three.
if(RCMIK_WITH_IPOPT AND RCMIK_WITH_NLOPT AND RCMIK_WITH_CERES)
  rcmik_add_test(nlp_solver_test SOURCES nlp_solver_test.cc)
  target_compile_definitions(nlp_solver_test
                             PRIVATE RCMIK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
else()
  message(STATUS "rcmik: nlp_solver_test off (it needs the Ceres, NLopt and Ipopt backends)")
endif()
