# Unit tests of hyq_estimator (components/estimator).
add_executable(hyq_estimator_tests
  test_estimator.cpp
  test_components.cpp
  test_no_alloc.cpp
  test_foot_rolling.cpp
  test_com_offset.cpp)
target_link_libraries(hyq_estimator_tests PRIVATE hyq_test_alloc_counter hyq_estimator hyq_model GTest::gtest_main)
target_compile_definitions(hyq_estimator_tests PRIVATE HYQ_TEST_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
gtest_discover_tests(hyq_estimator_tests TEST_PREFIX "estimator." DISCOVERY_TIMEOUT 60)
