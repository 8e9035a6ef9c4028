# Unit tests of hyq_scenario_metrics (components/scenario).
add_executable(hyq_scenario_tests metrics_test.cpp)
target_link_libraries(hyq_scenario_tests PRIVATE hyq_scenario_metrics GTest::gtest_main)
gtest_discover_tests(hyq_scenario_tests TEST_PREFIX "scenario." DISCOVERY_TIMEOUT 60)
