# ninja_walk: HyQ crosses the 1.5 m x 6 cm bridge (paper §V-A3,
# Fig. 1) on two point feet at a time, from FullStance on the start platform
# to FullStance on the far one (config/motion/ninja_walk.yaml).
name: ninja_walk
world: bridge
mode: lockstep
duration_s: 55
seed: 1

# Four feet in line on the start platform, front feet at the bridge's start,
# the CoM over the first stance pair's line (config/robot/postures.yaml).
initial_posture: bridge_start

processes:
  - executable: hyq_recorder
  - executable: hyq_joint_impedance
    config: joint_impedance.yaml
    set: {standing_posture: bridge_start}
  - executable: hyq_estimator
    config: estimator.yaml
  - executable: hyq_balancer
    config: balancer.yaml
  - executable: hyq_motion_generator
    config: motion/ninja_walk.yaml
  - executable: hyq_sim
    config: sim.yaml

metrics:
  kinds: [stand, walk]        # against the world's bridge (config/world/)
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
