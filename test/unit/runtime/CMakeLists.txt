# Unit tests of hyq_runtime (components/runtime): configuration, loop
# statistics, latency histogram, status board, input checks, QoS files.
add_executable(hyq_runtime_tests
  config_test.cpp
  loop_stats_test.cpp
  latency_histogram_test.cpp
  lockstep_followers_test.cpp
  stamp_pairing_test.cpp
  step_loop_test.cpp
  qos_files_test.cpp
  status_test.cpp
  validate_test.cpp
  posture_test.cpp)
target_link_libraries(hyq_runtime_tests PRIVATE hyq_runtime hyq_model hyq_msgs GTest::gmock GTest::gtest_main)
gtest_discover_tests(hyq_runtime_tests TEST_PREFIX "runtime." DISCOVERY_TIMEOUT 60)
