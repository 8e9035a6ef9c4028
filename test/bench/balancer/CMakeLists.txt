# Benchmark of one balancer cycle: build/bin/bench_balancer
add_executable(bench_balancer bench_balancer.cpp)
target_link_libraries(bench_balancer PRIVATE hyq_balancer benchmark::benchmark)
target_compile_definitions(bench_balancer PRIVATE HYQ_BENCH_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
