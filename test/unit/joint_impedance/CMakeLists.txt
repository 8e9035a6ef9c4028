# Unit tests of hyq_joint_impedance_law (components/joint_impedance).
add_executable(hyq_joint_impedance_tests joint_impedance_test.cpp)
target_link_libraries(hyq_joint_impedance_tests PRIVATE hyq_joint_impedance_law GTest::gtest_main)
gtest_discover_tests(hyq_joint_impedance_tests TEST_PREFIX "joint_impedance." DISCOVERY_TIMEOUT 60)
