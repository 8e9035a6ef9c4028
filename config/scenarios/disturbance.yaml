# disturbance (the paper's Fig. 4): balancing on RF-LH, a constant
# push on the trunk perpendicular to the support line, 10 s per level,
# rising by 2.5 N a level until a swing leg or another body touches the
# ground (48 levels, to 120 N). max_force_n is the last level survived with
# every level before it (paper: 15 N; goal 25 N).
name: disturbance
world: flat
mode: lockstep
duration_s: 492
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
    config: motion/disturbance.yaml
  - executable: hyq_sim
    config: sim.yaml

timeline:
  # n = e_z x unit(RF - LH) in the home stance: horizontal, across the line
  - at_s: 10.0
    force_ramp: {body: trunk, direction: [0.661, 0.751, 0.0], first_n: 2.5, step_n: 2.5, levels: 48, level_s: 10.0}

plots: [fig4]          # PNG files beside the trace (hyq_plot)

metrics:
  kinds: [stand, disturbance]
  settle_s: 1.0
  steady_s: 3.0          # steady-state y_h: the mean over the last 3 s of each level
  fall_height_m: 0.3

pass:
  max_force_n: {min: 25}
  torque_commands_missed: {max: 0}

# Paced at 1 kHz wall clock on a shared machine, a command now and then
# comes too late for its step; the robot's watchdog must never trip.
pass_realtime:
  torque_commands_missed: ~
  torque_commands_missed_fraction: {max: 0.05}
  watchdog_trips: {max: 0}
