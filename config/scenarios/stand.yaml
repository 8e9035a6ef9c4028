# stand: HyQ starts slightly above flat ground in the home posture, lands on
# its four feet and holds for 30 s of robot time under the joint impedance
# alone.
name: stand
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
  - executable: hyq_sim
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
