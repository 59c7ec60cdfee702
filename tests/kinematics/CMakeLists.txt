# Kinematics tests. The KDL agreement test builds its reference chain with
# urdfdom + orocos-kdl itself (no kdl_parser).
find_package(orocos_kdl REQUIRED)

rcmik_add_test(kdl_agreement_test SOURCES kdl_agreement_test.cc
               LIBS rcmik_kdl_chain urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
target_include_directories(kdl_agreement_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
rcmik_add_test(model_test SOURCES model_test.cc LIBS GTest::gmock)
rcmik_add_test(chains_test SOURCES chains_test.cc)

# lead's tests
rcmik_add_test(se3_test SOURCES se3_test.cc)
rcmik_add_test(derivatives_test SOURCES derivatives_test.cc)
rcmik_add_test(allocation_test SOURCES allocation_test.cc LIBS rcmik_allocation_counter)

# the robot test set of docs/chains.md (issue 10)
rcmik_add_test(robot_set_chains_test SOURCES robot_set_chains_test.cc)
