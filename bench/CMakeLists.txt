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
# Kinematics on KC-1, KC-2 and the synthetic 9-40 joint chains
# (tests/support/synthetic_chain.h), side by side with orocos-kdl when found.
rcmik_add_benchmark(kinematics_benchmark SOURCES kinematics_benchmark.cc
                    ${PROJECT_SOURCE_DIR}/tests/support/synthetic_chain.cc)
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  target_sources(kinematics_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/kdl_chain.cc)
  target_link_libraries(kinematics_benchmark PRIVATE urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
  target_include_directories(kinematics_benchmark SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_compile_definitions(kinematics_benchmark PRIVATE RCMIK_BENCH_WITH_KDL)
else()
  message(STATUS "rcmik: kinematics_benchmark without the orocos-kdl comparison "
                 "(orocos_kdl not found: apt-get install liborocos-kdl-dev)")
endif()
# Cost against chain length (docs/scaling.md): solver Step and path point on
# the synthetic chains; bench/run_scaling_benchmarks.sh runs it with the above.
rcmik_add_benchmark(scaling_benchmark SOURCES scaling_benchmark.cc
                    ${PROJECT_SOURCE_DIR}/tests/support/synthetic_chain.cc)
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
