add_library(rcmik_test_support STATIC data_files.cc finite_difference.cc shaft_distance.cc
                                      stack_of_types.cc synthetic_chain.cc)
target_link_libraries(rcmik_test_support PUBLIC rcmik::rcmik GTest::gtest)
target_include_directories(rcmik_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(rcmik_test_support PRIVATE RCMIK_DATA_DIR="${RCMIK_DATA_DIR}"
                           RCMIK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
rcmik_set_warnings(rcmik_test_support)

# The Ipopt QP reference the in-house QP backend is checked against (tests and
# qp_benchmark; not part of the installed library).
if(RCMIK_WITH_IPOPT)
  add_library(rcmik_ipopt_qp STATIC ipopt_qp_solver.cc)
  target_link_libraries(rcmik_ipopt_qp PUBLIC rcmik::rcmik PRIVATE PkgConfig::IPOPT)
  target_include_directories(rcmik_ipopt_qp PUBLIC ${PROJECT_SOURCE_DIR})
  rcmik_set_warnings(rcmik_ipopt_qp)
endif()

# Replaces the global allocation functions: link only into allocation tests.
add_library(rcmik_allocation_counter OBJECT allocation_counter.cc)
target_include_directories(rcmik_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
rcmik_set_warnings(rcmik_allocation_counter)

# The orocos-kdl reference chain from urdfdom (kdl_agreement_test; the bench
# compiles kdl_chain.cc itself, so that it builds without the tests).
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_library(rcmik_kdl_chain STATIC kdl_chain.cc)
  target_link_libraries(rcmik_kdl_chain PUBLIC urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
  target_include_directories(rcmik_kdl_chain PUBLIC ${PROJECT_SOURCE_DIR})
  target_include_directories(rcmik_kdl_chain SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS})
  rcmik_set_warnings(rcmik_kdl_chain)
endif()
