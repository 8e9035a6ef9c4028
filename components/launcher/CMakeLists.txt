# Starting and stopping processes; DDS domain leases (runner and tests).
add_library(hyq_launcher STATIC src/process_group.cpp)
target_include_directories(hyq_launcher PUBLIC include)

# Deployment manifests (deploy/manifests) and hyq_launch, which starts one
# host's share of a deployment.
add_library(hyq_deploy STATIC src/manifest.cpp)
target_include_directories(hyq_deploy PUBLIC include)
target_link_libraries(hyq_deploy PUBLIC hyq_launcher hyq_runtime)
add_executable(hyq_launch src/launch_main.cpp)
target_link_libraries(hyq_launch PRIVATE hyq_deploy CLI11::CLI11)

# A Fast DDS discovery server, for deployments without multicast.
add_executable(hyq_discovery_server src/discovery_server_main.cpp)
target_link_libraries(hyq_discovery_server PRIVATE hyq_runtime CLI11::CLI11)
