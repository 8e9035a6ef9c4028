# Unit tests of the motion generator's state machine (components/motion_generator).
add_executable(hyq_motion_generator_tests motion_generator_test.cpp line_walk_test.cpp start_posture_test.cpp)
# yaml-cpp: start_posture_test reads the scenario's configuration
target_link_libraries(hyq_motion_generator_tests PRIVATE hyq_motion_generator_lib yaml-cpp GTest::gtest_main)
target_compile_definitions(hyq_motion_generator_tests PRIVATE HYQ_TEST_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf"
                                                          HYQ_TEST_CONFIG_DIR="${HYQ_CONFIG_DIR}")
gtest_discover_tests(hyq_motion_generator_tests TEST_PREFIX "motion_generator." DISCOVERY_TIMEOUT 60)
