include(GoogleTest)
# Each test folder is added when present.
foreach(dir support unit/runtime unit/recorder unit/model unit/support_line unit/sim unit/joint_impedance
            unit/scenario unit/estimator unit/balancer unit/motion_generator integration
            bench/model bench/sim bench/loop bench/estimator bench/balancer bench)
  if(dir MATCHES "^bench" AND NOT HYQ_BENCHMARKS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
