# Benchmark of hyq_estimator: build/bin/bench_estimator
add_executable(bench_estimator bench_estimator.cpp)
target_include_directories(bench_estimator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../unit/estimator)
target_link_libraries(bench_estimator PRIVATE hyq_estimator hyq_model benchmark::benchmark)
target_compile_definitions(bench_estimator PRIVATE HYQ_BENCH_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
