# Unit tests of the motion generator's state machine (components/motion_generator).
add_executable(hyq_motion_generator_tests motion_generator_test.cpp line_walk_test.cpp)
target_link_libraries(hyq_motion_generator_tests PRIVATE hyq_motion_generator_lib GTest::gtest_main)
target_compile_definitions(hyq_motion_generator_tests PRIVATE HYQ_TEST_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
gtest_discover_tests(hyq_motion_generator_tests TEST_PREFIX "motion_generator." DISCOVERY_TIMEOUT 60)
