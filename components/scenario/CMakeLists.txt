add_library(hyq_scenario_metrics STATIC src/metrics.cpp)
target_include_directories(hyq_scenario_metrics PUBLIC include)
target_link_libraries(hyq_scenario_metrics PUBLIC Eigen3::Eigen PRIVATE hyq_balancer)

# The scenario runner's pieces: the scenario file read whole (ScenarioSpec)
# and the metrics from a trace (TraceMetrics); no DDS endpoints.
add_library(hyq_scenario_runner STATIC src/scenario_spec.cpp src/trace_metrics.cpp)
target_include_directories(hyq_scenario_runner PUBLIC include)
target_link_libraries(hyq_scenario_runner PUBLIC hyq_scenario_metrics hyq_runtime PRIVATE hyq_world hyq_mcap hyq_msgs)

add_executable(hyq_scenario src/scenario_main.cpp src/scenario_run.cpp)
target_link_libraries(hyq_scenario PRIVATE hyq_scenario_runner hyq_world hyq_runtime hyq_launcher hyq_model CLI11::CLI11)

# Scripted postures (library) and the process that plays them as impedance references.
add_library(hyq_posture_script STATIC src/posture_script.cpp)
target_include_directories(hyq_posture_script PUBLIC include)
target_link_libraries(hyq_posture_script PUBLIC hyq_model Eigen3::Eigen)

add_executable(hyq_posture_player src/posture_player_main.cpp)
target_link_libraries(hyq_posture_player PRIVATE hyq_posture_script hyq_runtime hyq_model)

# hyq_sweep: a scenario over seeds and configuration variants (Debian's python3-yaml, -matplotlib).
configure_file(sweep/hyq_sweep.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hyq_sweep COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
