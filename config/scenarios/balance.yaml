# balance (issue 5): from four-leg stance, lift LF-RH and balance on RF-LH
# for 60 s, then the same on the other pair; the estimator is the balancer's
# only state source (config/motion/balance.yaml).
name: balance
world: flat
mode: lockstep
duration_s: 132
seed: 1

initial_posture:
  base_position: [0.0, 0.0, 0.62]
  base_orientation: [1.0, 0.0, 0.0, 0.0]
  q: [-0.2, 0.75, -1.5,  -0.2, 0.75, -1.5,  -0.2, -0.75, 1.5,  -0.2, -0.75, 1.5]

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
  swing_foot_contacts: {max: 0}
  torque_commands_missed: {max: 0}
