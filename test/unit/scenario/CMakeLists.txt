# Unit tests of hyq_scenario_metrics, hyq_scenario_runner and hyq_posture_script (components/scenario).
add_executable(hyq_scenario_tests metrics_test.cpp balance_metrics_test.cpp walk_metrics_test.cpp posture_script_test.cpp
                                  scenario_spec_test.cpp)
target_link_libraries(hyq_scenario_tests PRIVATE hyq_scenario_metrics hyq_scenario_runner hyq_posture_script GTest::gtest_main)
target_compile_definitions(hyq_scenario_tests PRIVATE HYQ_TEST_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
gtest_discover_tests(hyq_scenario_tests TEST_PREFIX "scenario." DISCOVERY_TIMEOUT 60)
