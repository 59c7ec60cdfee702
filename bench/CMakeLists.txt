find_package(benchmark REQUIRED)

# rcmik_add_benchmark(NAME SOURCES src... [LIBS lib...])
function(rcmik_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE rcmik::rcmik benchmark::benchmark ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE RCMIK_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  rcmik_set_warnings(${name})
endfunction()
rcmik_add_benchmark(kinematics_benchmark SOURCES kinematics_benchmark.cc)
rcmik_add_benchmark(solver_benchmark SOURCES solver_benchmark.cc)

if(RCMIK_WITH_IPOPT)
  # QP backends (in-house Goldfarb-Idnani vs Ipopt reference); problem
  # generators shared with tests/solvers/qp.
  rcmik_add_benchmark(qp_benchmark SOURCES qp_benchmark.cc
                      ${PROJECT_SOURCE_DIR}/tests/solvers/qp/qp_test_problems.cc
                      ${PROJECT_SOURCE_DIR}/tests/support/ipopt_qp_solver.cc
                      LIBS PkgConfig::IPOPT)
endif()
# The NLP backends side by side, and TRAC-IK's protocol over the restart and
# racing solvers: both name every backend.
if(RCMIK_WITH_IPOPT AND RCMIK_WITH_NLOPT AND RCMIK_WITH_CERES)
  rcmik_add_benchmark(nlp_benchmark SOURCES nlp_benchmark.cc)
  # Independent targets in TRAC-IK's protocol (docs/global_ik.md): a plain program.
  add_executable(global_ik_benchmark global_ik_benchmark.cc)
  target_link_libraries(global_ik_benchmark PRIVATE rcmik::rcmik)
  target_compile_definitions(global_ik_benchmark PRIVATE RCMIK_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  rcmik_set_warnings(global_ik_benchmark)
endif()
