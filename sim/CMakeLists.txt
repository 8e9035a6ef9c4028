# hyq_sim_world: HyQ in ODE, built from the URDF, and the sensors and actuators
# between it and the controllers (no DDS). hyq_sim: the process.
add_library(hyq_sim_world STATIC src/robot_description.cpp src/sim_world.cpp src/robot_io.cpp src/sim_backend.cpp)
target_include_directories(hyq_sim_world PUBLIC include)
target_link_libraries(hyq_sim_world PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ODE ${urdfdom_LIBRARIES})
target_include_directories(hyq_sim_world PRIVATE ${urdfdom_INCLUDE_DIRS})

# hyq_world: the world file (config/world/), read by the simulator and the scenario runner
add_library(hyq_world STATIC src/world_file.cpp)
target_include_directories(hyq_world PUBLIC include)
target_link_libraries(hyq_world PUBLIC hyq_runtime)

add_executable(hyq_sim src/sim_main.cpp src/sim_setup.cpp src/sim_app.cpp)
target_link_libraries(hyq_sim PRIVATE hyq_sim_world hyq_world hyq_model hyq_runtime CLI11::CLI11)

# hyq_sim_control: pause or resume the simulator (a deployment's start)
add_executable(hyq_sim_control src/sim_control_main.cpp)
target_link_libraries(hyq_sim_control PRIVATE hyq_runtime CLI11::CLI11)
