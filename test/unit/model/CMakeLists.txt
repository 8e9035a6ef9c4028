# Unit tests of hyq_model (components/model).
add_executable(hyq_model_tests
  test_load.cpp
  test_kinematics.cpp
  test_dynamics.cpp
  test_gravity_compensation.cpp
  test_leg_ik.cpp
  test_no_alloc.cpp
  test_tool.cpp)
target_link_libraries(hyq_model_tests PRIVATE hyq_test_alloc_counter hyq_model urdfdom::urdfdom_model GTest::gtest_main)
target_compile_definitions(hyq_model_tests PRIVATE
  HYQ_TEST_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf"
  HYQ_MODEL_TOOL="$<TARGET_FILE:hyq_model_cli>")
add_dependencies(hyq_model_tests hyq_model_cli)
gtest_discover_tests(hyq_model_tests TEST_PREFIX "model." DISCOVERY_TIMEOUT 60)
