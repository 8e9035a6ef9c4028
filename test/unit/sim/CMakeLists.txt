# Unit tests of hyq_sim_world (sim/): the robot description from the URDF,
# the ODE world, and the rigid-body model (hyq_model) against the simulator.
add_executable(hyq_sim_tests
  robot_description_test.cpp
  sim_world_test.cpp
  model_vs_sim_test.cpp
  robot_io_test.cpp
  sim_backend_test.cpp
  world_file_test.cpp)
target_link_libraries(hyq_sim_tests PRIVATE hyq_sim_world hyq_world hyq_model GTest::gmock GTest::gtest_main)
target_compile_definitions(hyq_sim_tests PRIVATE HYQ_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
gtest_discover_tests(hyq_sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)
