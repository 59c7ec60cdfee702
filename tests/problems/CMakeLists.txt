# problems/: paths (eqs. 22-23, CSV) and scenario files.
rcmik_add_test(path_test SOURCES path_test.cc LIBS GTest::gmock)
rcmik_add_test(scenario_test SOURCES scenario_test.cc LIBS GTest::gmock)
rcmik_add_test(joint_sampler_test SOURCES joint_sampler_test.cc)
rcmik_add_test(number_test SOURCES number_test.cc)
rcmik_add_test(ik_evaluation_test SOURCES ik_evaluation_test.cc)
