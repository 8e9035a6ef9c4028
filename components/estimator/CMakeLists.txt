# hyq_estimator: the state estimator algorithms (orientation filter, contact
# detection, position Kalman filter). Plain C++17 on Eigen and hyq_model; no
# DDS, no clock, no I/O.
add_library(hyq_estimator
  src/contact_detector.cpp
  src/orientation_filter.cpp
  src/leg_odometry_filter.cpp
  src/com_offset_estimator.cpp
  src/estimator.cpp)
add_library(hyq::estimator ALIAS hyq_estimator)
target_include_directories(hyq_estimator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyq_estimator PUBLIC hyq_model Eigen3::Eigen)
target_compile_features(hyq_estimator PUBLIC cxx_std_17)

# process: hyq_estimator (src/estimator_main.cpp) below
add_executable(hyq_estimator_process src/estimator_main.cpp src/estimator_io.cpp)
set_target_properties(hyq_estimator_process PROPERTIES OUTPUT_NAME hyq_estimator)
target_link_libraries(hyq_estimator_process PRIVATE hyq_estimator hyq_runtime hyq_model)
