# ninja_walk: HyQ crosses the 1.5 m x 6 cm bridge (paper §V-A3,
# Fig. 1) on two point feet at a time, from FullStance on the start platform
# to FullStance on the far one (config/motion/ninja_walk.yaml).
name: ninja_walk
world: bridge
mode: lockstep
duration_s: 55
seed: 1

# Four feet in line on the start platform (top at z = 0.6), front feet at the
# bridge's start, legs adducted; the first stance pair's feet (RF, LH) 0.2 m
# ahead of the others'. The trunk stands 3.2 mm left of the feet's centre
# line, so that the CoM is over the first pair's line (which crosses the
# CoM's x at y = +4.1 mm): balancing starts with the CoM on its line
# (docs/line_walk.md). Computed with
#   hyq_model ik --base -0.4735 0.0032 1.19 0 0 0 --feet -0.23 0.015 0.62175 \
#     -0.03 -0.015 0.62175 -0.717 0.015 0.62175 -0.917 -0.015 0.62175
# and dropped from 0.5 mm above.
initial_posture:
  base_position: [-0.4735, 0.0032, 1.1905]
  base_orientation: [1.0, 0.0, 0.0, 0.0]
  q: &line_posture [0.3309, 0.9152, -1.3624, 0.3208, 0.5659, -1.4225, 0.3309, -0.9152, 1.3624, 0.3208, -0.5659, 1.4225]

processes:
  - executable: hyq_recorder
    nice: 5
    rt_priority: 20
    cpus: [0]
  - executable: hyq_joint_impedance
    nice: -10
    rt_priority: 60
    cpus: [1]
    config: joint_impedance.yaml
    set: {standing_posture: *line_posture}
  - executable: hyq_estimator
    nice: -5
    rt_priority: 50
    cpus: [1]
    config: estimator.yaml
  - executable: hyq_balancer
    nice: -5
    rt_priority: 50
    cpus: [1]
    config: balancer.yaml
  - executable: hyq_motion_generator
    nice: -5
    rt_priority: 40
    cpus: [1]
    config: motion/ninja_walk.yaml
  - executable: hyq_sim
    nice: -10
    rt_priority: 60
    cpus: [1]
    config: sim.yaml

metrics:
  kinds: [stand, walk]        # the bridge's geometry comes from the simulator's config
  settle_s: 1.0
  fall_height_m: 0.9          # trunk 0.3 m above the platforms' top
  target_trunk_height_m: 1.19 # the start posture's, above the platforms' top at 0.6

plots: [fig6]

pass:
  crossed: true
  walk_finished: true
  fell: false
  foot_off_bridge: {max: 0}
  non_foot_contacts: {max: 0}
  self_contacts: {max: 0}     # no leg brushes another (the simulator's self-collision)
  swing_foot_contacts_moving: {max: 0}   # no swing foot on the ground while moving along the line or to its intersection
  time_s: {max: 60}
  torque_commands_missed: {max: 0}

pass_realtime:
  torque_commands_missed: ~
  torque_commands_missed_fraction: {max: 0.05}
  watchdog_trips: {max: 0}
