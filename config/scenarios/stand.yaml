# stand: HyQ starts slightly above flat ground in the home posture, lands on
# its four feet and holds for 30 s of robot time under the joint impedance
# alone.
name: stand
world: flat
mode: lockstep
duration_s: 30
seed: 1

initial_posture:
  base_position: [0.0, 0.0, 0.62]     # the feet start ~2.5 cm above the ground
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
  - executable: hyq_sim
    nice: -10
    rt_priority: 60
    cpus: [1]
    config: sim.yaml

metrics:
  settle_s: 2.0          # the landing is not part of the trunk-height statistics
  fall_height_m: 0.3

pass:
  fell: false
  self_contact_samples: {max: 0}   # no leg touches another
  trunk_height_error_m: {max: 0.03}
  torque_commands_missed: {max: 0}

# Paced at 1 kHz wall clock on a shared machine, a command now and then
# comes too late for its step; the robot's watchdog must never trip.
pass_realtime:
  torque_commands_missed: ~
  torque_commands_missed_fraction: {max: 0.05}
  watchdog_trips: {max: 0}
