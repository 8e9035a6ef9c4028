# hyq_balancer: the balance controller's algorithms (paper §III-IV;
# docs/balance_controller.md) on the support line's vocabulary (hyq_support_line): virtual pendulum states, kinematic mapping G_j/g_j,
# virtual dynamics, four-term gains, preview filter, combined solve (eq. 23).
# Plain C++17 on Eigen + hyq_model; no DDS, no clock, no I/O, no globals.
add_library(hyq_balancer
  src/virtual_states.cpp
  src/kinematic_mapping.cpp
  src/virtual_dynamics.cpp
  src/gains.cpp
  src/preview_filter.cpp
  src/balance_solve.cpp
  src/balancer.cpp
  src/balance_cycle.cpp)
add_library(hyq::balancer ALIAS hyq_balancer)
target_include_directories(hyq_balancer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyq_balancer PUBLIC hyq_support_line hyq_model Eigen3::Eigen)
target_compile_features(hyq_balancer PUBLIC cxx_std_17)

# process: hyq_balancer (src/balancer_main.cpp) below
add_executable(hyq_balancer_process src/balancer_main.cpp src/balancer_io.cpp)
set_target_properties(hyq_balancer_process PROPERTIES OUTPUT_NAME hyq_balancer)
target_link_libraries(hyq_balancer_process PRIVATE hyq_balancer hyq_runtime hyq_model)
