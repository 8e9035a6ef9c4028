# hyq_runtime: what every process shares (participant and QoS profiles,
# typed endpoints, command line, configuration, logging, status).
add_library(hyq_runtime STATIC src/process.cpp src/config.cpp src/posture.cpp src/status.cpp src/step_loop.cpp)
target_include_directories(hyq_runtime PUBLIC include)
target_link_libraries(hyq_runtime PUBLIC hyq_msgs fastrtps fastcdr yaml-cpp spdlog::spdlog Eigen3::Eigen
                      PRIVATE CLI11::CLI11 Threads::Threads)
target_compile_definitions(hyq_runtime PRIVATE HYQ_CONFIG_DIR="${HYQ_CONFIG_DIR}")

# The runtime's plain, DDS-free headers (input timing), for algorithm libraries.
add_library(hyq_runtime_core INTERFACE)
target_include_directories(hyq_runtime_core INTERFACE include)
