add_library(hyq_scenario_metrics STATIC src/metrics.cpp)
target_include_directories(hyq_scenario_metrics PUBLIC include)
target_link_libraries(hyq_scenario_metrics PUBLIC Eigen3::Eigen)

add_executable(hyq_scenario src/scenario_main.cpp)
target_link_libraries(hyq_scenario PRIVATE hyq_scenario_metrics hyq_runtime hyq_launcher hyq_sim_world hyq_model hyq_mcap CLI11::CLI11)
