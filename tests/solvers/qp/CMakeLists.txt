# QP backend tests: the conformance suite (both backends), unit tests of the
# in-house solver, and the allocation test (its own binary: it replaces the
# global allocation functions).
set(QP_TEST_SUPPORT qp_test_problems.cc qp_kkt.cc)
# The conformance suite and the unit tests compare with the Ipopt reference.
if(RCMIK_WITH_IPOPT)
  rcmik_add_test(qp_conformance_test SOURCES qp_conformance_test.cc ${QP_TEST_SUPPORT}
                 LIBS rcmik_ipopt_qp)
  rcmik_add_test(goldfarb_idnani_test SOURCES goldfarb_idnani_test.cc ${QP_TEST_SUPPORT}
                 LIBS GTest::gmock rcmik_ipopt_qp)
endif()
rcmik_add_test(equality_qp_test SOURCES equality_qp_test.cc ${QP_TEST_SUPPORT})
rcmik_add_test(dense_cholesky_test SOURCES dense_cholesky_test.cc)
rcmik_add_test(qp_allocation_test SOURCES qp_allocation_test.cc ${QP_TEST_SUPPORT}
               LIBS rcmik_allocation_counter)
