# balance: from four-leg stance, lift LF-RH and balance on RF-LH
# for 60 s, then the same on the other pair; the estimator is the balancer's
# only state source (config/motion/balance.yaml).
name: balance
world: flat
mode: lockstep
duration_s: 132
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
    config: motion/balance.yaml
  - executable: hyq_sim
    config: sim.yaml

metrics:
  kinds: [stand, balance]
  settle_s: 1.0
  balance_settle_s: 5.0   # after entering balance: the lift-off transient is over
  fall_height_m: 0.3

pass:
  fell: false
  balanced_s: {min: 119}
  max_com_line_distance_m: {max: 0.01}
  non_foot_contacts: {max: 0}
  self_contact_samples: {max: 0}   # no leg touches another
  swing_foot_contacts: {max: 0}
  torque_commands_missed: {max: 0}

# Paced at 1 kHz wall clock on a shared machine, a command now and then
# comes too late for its step; the robot's watchdog must never trip.
pass_realtime:
  torque_commands_missed: ~
  torque_commands_missed_fraction: {max: 0.05}
  watchdog_trips: {max: 0}
