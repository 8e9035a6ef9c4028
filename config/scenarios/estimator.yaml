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

initial_posture:
  base_position: [0.0, 0.0, 0.62]
  base_orientation: [1.0, 0.0, 0.0, 0.0]
  q: [-0.2, 0.75, -1.5,  -0.2, 0.75, -1.5,  -0.2, -0.75, 1.5,  -0.2, -0.75, 1.5]

# The control path first when the cores are busy (nice, and SCHED_FIFO rt_priority;
# best effort, realtime runs only), all of it on CPU 1 and the recorder on CPU 0:
# a stall of the machine then stops the whole loop at once, and the simulator's
# schedule slips instead of the controllers falling behind it.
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
  - executable: hyq_posture_player
    nice: -5
    rt_priority: 40
    cpus: [1]
    config: posture/estimator_excitation.yaml
  - executable: hyq_estimator
    nice: -5
    rt_priority: 50
    cpus: [1]
    config: estimator.yaml
  - executable: hyq_sim
    nice: -10
    rt_priority: 60
    cpus: [1]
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
