rcmik_add_test(solver_conformance_test SOURCES solver_conformance_test.cc LIBS GTest::gmock)
rcmik_add_test(robot_set_test SOURCES robot_set_test.cc)
rcmik_add_test(conflict_test SOURCES conflict_test.cc)
target_compile_definitions(conflict_test PRIVATE RCMIK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
rcmik_add_test(hqp_slack_test SOURCES hqp_slack_test.cc)
rcmik_add_test(optimisation_phase_test SOURCES optimisation_phase_test.cc)
rcmik_add_test(limit_escape_test SOURCES limit_escape_test.cc)
rcmik_add_test(seed_predictor_test SOURCES seed_predictor_test.cc)
rcmik_add_test(secant_model_test SOURCES secant_model_test.cc)
rcmik_add_test(solver_allocation_test SOURCES solver_allocation_test.cc
               LIBS rcmik_allocation_counter)

foreach(family qp nlp global)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
rcmik_add_test(start_configuration_test SOURCES start_configuration_test.cc LIBS GTest::gmock)
target_compile_definitions(start_configuration_test
                           PRIVATE RCMIK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
# Distance constraints and the moving trocar, checked with orocos-kdl FK; the
# test names ipopt, nlopt and ceres, so it needs the three backends.
find_package(orocos_kdl REQUIRED)
if(RCMIK_WITH_IPOPT AND RCMIK_WITH_NLOPT AND RCMIK_WITH_CERES)
  rcmik_add_test(distance_constraint_test SOURCES distance_constraint_test.cc
                 LIBS rcmik_kdl_chain urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
  target_include_directories(distance_constraint_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_compile_definitions(distance_constraint_test
                             PRIVATE RCMIK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endif()
