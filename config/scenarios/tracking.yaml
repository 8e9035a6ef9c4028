# tracking (the paper's Fig. 5): balancing on RF-LH with the trunk
# at about 0.47 m and the swing legs wide open, y_h follows fast ramps, slow
# ramps and a sine (config/motion/tracking.yaml). Paper: 6 % overshoot after
# the fast ramps, 2 % after the slow ones; goal 3 % and 1 %.
name: tracking
world: flat
mode: lockstep
duration_s: 60
seed: 1

initial_posture: home            # config/robot/postures.yaml

# Each process scheduled as config/scheduling.yaml says.
processes:
  - executable: hyq_recorder
  - executable: hyq_joint_impedance
    config: joint_impedance.yaml
  - executable: hyq_estimator
    config: estimator.yaml
  - executable: hyq_balancer
    config: balancer.yaml
  - executable: hyq_motion_generator
    config: motion/tracking.yaml
  - executable: hyq_sim
    config: sim.yaml

plots: [fig5]          # PNG files beside the trace (hyq_plot)

metrics:
  kinds: [stand, balance, tracking]
  settle_s: 1.0
  balance_settle_s: 3.0
  fast_ramp_max_s: 1.0    # ramps up to 1 s are fast
  lean_window_s: 0.5
  fall_height_m: 0.3

pass:
  fell: false
  non_foot_contacts: {max: 0}
  self_contact_samples: {max: 0}   # no leg touches another
  swing_foot_contacts: {max: 0}
  overshoot_fast_pct: {max: 3}
  overshoot_slow_pct: {max: 1}
  ramps_fast: {min: 3}        # the three fast and three slow ramps of motion/tracking.yaml were recognised
  ramps_slow: {min: 3}
  lean_before_ramp: true
  torque_commands_missed: {max: 0}

# Paced at 1 kHz wall clock on a shared machine, a command now and then
# comes too late for its step; the robot's watchdog must never trip.
pass_realtime:
  torque_commands_missed: ~
  torque_commands_missed_fraction: {max: 0.05}
  watchdog_trips: {max: 0}
