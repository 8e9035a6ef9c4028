# The motion generator: the state machine of the paper's Fig. 3 (library) and its process.
add_library(hyq_motion_generator_lib STATIC src/motion_generator.cpp src/line_walk.cpp)
target_include_directories(hyq_motion_generator_lib PUBLIC include)
target_link_libraries(hyq_motion_generator_lib PUBLIC hyq_support_line hyq_model Eigen3::Eigen)

add_executable(hyq_motion_generator src/motion_generator_main.cpp src/motion_generator_io.cpp)
target_link_libraries(hyq_motion_generator PRIVATE hyq_motion_generator_lib hyq_runtime hyq_model)
