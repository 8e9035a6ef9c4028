# Unit tests of the support line's vocabulary (components/support_line).
add_executable(hyq_support_line_tests support_line_test.cpp)
target_link_libraries(hyq_support_line_tests PRIVATE hyq_support_line GTest::gtest_main)
target_compile_definitions(hyq_support_line_tests PRIVATE HYQ_TEST_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
gtest_discover_tests(hyq_support_line_tests TEST_PREFIX "support_line." DISCOVERY_TIMEOUT 60)
