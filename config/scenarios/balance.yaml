# balance: from four-leg stance, lift LF-RH and balance on RF-LH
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
    config: motion/balance.yaml
  - executable: hyq_sim
    nice: -10
    rt_priority: 60
    cpus: [1]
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
