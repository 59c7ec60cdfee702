add_library(rcmik_test_support STATIC finite_difference.cc)
    target_link_libraries(rcmik_test_support PUBLIC rcmik::rcmik GTest::gtest)
        target_include_directories(rcmik_test_support PUBLIC ${PROJECT_SOURCE_DIR})
            rcmik_set_warnings(rcmik_test_support)
