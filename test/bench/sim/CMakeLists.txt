add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE hyq_sim_world benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE HYQ_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
