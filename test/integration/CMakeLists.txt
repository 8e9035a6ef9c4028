# Separate processes over real DDS on loopback, each test on a DDS domain of
# its own (hyq::launcher::DomainLease), so ctest -j runs them side by side.
add_executable(hyq_integration_tests test_system.cpp test_bad_input.cpp test_scenario.cpp test_sim_io.cpp test_launcher.cpp
                                     test_deploy.cpp)
target_link_libraries(hyq_integration_tests PRIVATE hyq_runtime hyq_launcher hyq_deploy hyq_mcap GTest::gtest_main GTest::gmock)
target_compile_definitions(hyq_integration_tests PRIVATE HYQ_CONFIG_DIR="${HYQ_CONFIG_DIR}"
                           HYQ_SOURCE_DIR="${HYQ_SOURCE_DIR}")
add_dependencies(hyq_integration_tests hyq_sim hyq_joint_impedance hyq_recorder hyq_scenario hyq_trace
                 hyq_estimator_process hyq_balancer_process hyq_motion_generator hyq_posture_player hyq_launch hyq_sim_control hyq_discovery_server)
gtest_discover_tests(hyq_integration_tests TEST_PREFIX "integration." PROPERTIES LABELS integration
                     DISCOVERY_TIMEOUT 30)

# The acceptance run of `stand`: `deploy/hyq run stand --lockstep` passes.
add_test(NAME scenario.stand
         COMMAND hyq_scenario stand --lockstep --quiet --out ${CMAKE_BINARY_DIR}/test-out/stand)
set_tests_properties(scenario.stand PROPERTIES LABELS scenario TIMEOUT 600)

# Acceptance runs of issues 4, 5 and 6, the paper's controller beside this
# one (*_paper) and the realistic robot (*_realistic) (lockstep; each leaves
# its trace, metrics.json and plots in build/test-out/NAME).
foreach(name estimator balance balance_noise disturbance tracking ninja_walk
             balance_paper disturbance_paper tracking_paper balance_realistic disturbance_realistic)
  add_test(NAME scenario.${name}
           COMMAND hyq_scenario ${name} --lockstep --quiet --out ${CMAKE_BINARY_DIR}/test-out/${name})
  set_tests_properties(scenario.${name} PROPERTIES LABELS scenario TIMEOUT 1200)
endforeach()

# The walk's robustness run: the Ninja walk with sensor noise and a lateral
# push at a moment (and side) drawn from the seed, for ten seeds (long: about
# a minute each).
foreach(seed RANGE 1 10)
  add_test(NAME scenario.ninja_walk_robust.seed${seed}
           COMMAND hyq_scenario ninja_walk_robust --lockstep --quiet --seed ${seed}
                   --out ${CMAKE_BINARY_DIR}/test-out/ninja_walk_robust-seed${seed})
  set_tests_properties(scenario.ninja_walk_robust.seed${seed} PROPERTIES LABELS "scenario;long" TIMEOUT 1200)
endforeach()

# deploy/hyq sweep: two variants of `stand` over two seeds, four real runs;
# the summary must hold both variants with both of their runs passed.
add_test(NAME scenario.sweep
         COMMAND sh -c "rm -rf '${CMAKE_BINARY_DIR}/test-out/sweep' && \
'${CMAKE_BINARY_DIR}/bin/hyq_sweep' stand --seeds 1-2 --set hyq_sim.noise.enabled=false,true --duration 3 -j 2 \
--out '${CMAKE_BINARY_DIR}/test-out/sweep' && \
test $(grep -c ',2,2,1' '${CMAKE_BINARY_DIR}/test-out/sweep/summary.csv') -eq 2 && \
test -s '${CMAKE_BINARY_DIR}/test-out/sweep/sweep.png' && \
test $(wc -l < '${CMAKE_BINARY_DIR}/test-out/sweep/runs.csv') -eq 5")
set_tests_properties(scenario.sweep PROPERTIES LABELS scenario TIMEOUT 600)
