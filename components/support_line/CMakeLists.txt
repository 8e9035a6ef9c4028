# hyq_support_line: the support line, its virtual coordinates and the chart
# q(y) (paper §IV), the stance pairs and the walk's modes: the vocabulary the
# balancer, the motion generator and the metrics share. Eigen + hyq_model only.
add_library(hyq_support_line src/types.cpp src/chart.cpp src/motion_mode.cpp)
target_include_directories(hyq_support_line PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyq_support_line PUBLIC hyq_model Eigen3::Eigen)
target_compile_features(hyq_support_line PUBLIC cxx_std_17)
