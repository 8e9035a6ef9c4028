# Benchmarks of hyq_model: build/bin/bench_model
add_executable(bench_model bench_model.cpp)
target_link_libraries(bench_model PRIVATE hyq_model benchmark::benchmark)
target_compile_definitions(bench_model PRIVATE HYQ_BENCH_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
