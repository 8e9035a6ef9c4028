# hyq_model: rigid-body model of HyQ (kinematics, dynamics, leg IK) from the URDF.
# Plain C++17 on Eigen + urdfdom; no DDS, no clock, no I/O besides loading the URDF.
add_library(hyq_model
  src/model.cpp
  src/configuration.cpp
  src/kinematics.cpp
  src/dynamics.cpp
  src/gravity_compensation.cpp
  src/leg_ik.cpp)
add_library(hyq::model ALIAS hyq_model)
target_include_directories(hyq_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyq_model PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model)
target_compile_features(hyq_model PUBLIC cxx_std_17)

# Command-line tool: build/bin/hyq_model (target name differs from the library's).
add_executable(hyq_model_cli tools/hyq_model_main.cpp tools/eval_json.cpp)
set_target_properties(hyq_model_cli PROPERTIES OUTPUT_NAME hyq_model)
target_link_libraries(hyq_model_cli PRIVATE hyq_model CLI11::CLI11)
target_compile_definitions(hyq_model_cli PRIVATE
  HYQ_DEFAULT_URDF="${HYQ_CONFIG_DIR}/robot/hyq.urdf")
