# estimator: the state estimator against the simulator's ground
# truth, with the sensor noise and bias of config/sim.yaml switched on. The
# posture player sways the trunk over four feet, then shifts it over the
# RF-LH-RH triangle and lifts LF by 8 cm and puts it down again
# (config/posture/estimator_excitation.yaml); the joint impedance tracks it.
name: estimator
world: flat
mode: lockstep
duration_s: 30
seed: 1

initial_posture: home            # config/robot/postures.yaml

# Each process scheduled as config/scheduling.yaml says.
processes:
  - executable: hyq_recorder
  - executable: hyq_joint_impedance
    config: joint_impedance.yaml
  - executable: hyq_posture_player
    config: posture/estimator_excitation.yaml
  - executable: hyq_estimator
    config: estimator.yaml
  - executable: hyq_sim
    config: sim.yaml
    set: {noise.enabled: true}

metrics:
  kinds: [stand, estimator]
  settle_s: 1.5          # the drop onto the ground is not part of the statistics
  fall_height_m: 0.3

pass:
  fell: false
  self_contact_samples: {max: 0}   # no leg touches another
  orientation_rms_deg: {max: 0.5}
  base_velocity_rms_mps: {max: 0.02}
  com_xy_error_max_m: {max: 0.01}
  contact_accuracy: {min: 0.99}
  torque_commands_missed: {max: 0}

# Paced at 1 kHz wall clock on a shared machine, a command now and then
# comes too late for its step; the robot's watchdog must never trip.
pass_realtime:
  torque_commands_missed: ~
  torque_commands_missed_fraction: {max: 0.05}
  watchdog_trips: {max: 0}
