# Unit tests of hyq_balancer (components/balancer).
add_executable(hyq_balancer_tests
  test_virtual_states.cpp
  test_kinematic_mapping.cpp
  test_virtual_dynamics.cpp
  test_gains_preview.cpp
  test_balance_solve.cpp
  test_balancer.cpp
  test_closed_loop.cpp
  test_no_alloc.cpp
  test_balance_cycle.cpp)
target_link_libraries(hyq_balancer_tests PRIVATE hyq_test_alloc_counter hyq_balancer hyq_model GTest::gtest_main)
target_compile_definitions(hyq_balancer_tests PRIVATE HYQ_TEST_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
gtest_discover_tests(hyq_balancer_tests TEST_PREFIX "balancer." DISCOVERY_TIMEOUT 60)
