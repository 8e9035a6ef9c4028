# hyq_sim: the ODE simulator of HyQ (robot backend).
urdf: robot/hyq.urdf            # relative to config/, or absolute
# joints, feet: the URDF's 12 joint and 4 foot link names in the system's order,
#   only for a URDF that names them otherwise than lf_haa_joint ... rh_kfe_joint, lf_foot ... rh_foot

mode: lockstep                  # lockstep | realtime (also --lockstep / --realtime)
control_period_s: 0.001         # 1 kHz
physics_substeps: 1
solver: step                    # step (ODE's exact LCP) | quickstep
stop_after_s: 0                 # > 0: stop stepping at this robot time (scenarios)
start_paused: false             # true: wait for a SIM_RESUME on hyq/sim/control

lockstep:
  # d: the command answering state k drives the steps from state k + d on
  # (0..10). 1 is the robot's own one control period of actuation delay;
  # physics and control then overlap. An offboard controller sees more
  # (config/sim_realistic.yaml: 2). In real time the transport is the delay.
  command_delay_steps: 1
  # Wall time to wait for the torque command answering a state before the
  # step goes ahead without it (counted as missed).
  timeout_s: 0.5
  # After a miss, wait only this long per step until commands return.
  degraded_timeout_s: 0.001
  # Readers off the control loop that report their progress (estimator,
  # recorder): the step waits while one is more than this much robot time
  # behind (within the writers' 1000-state history), ...
  follower_lag_s: 0.5
  # ... but not for one silent this long (wall time): it is gone.
  follower_timeout_s: 5.0

watchdog:
  timeout_s: 0.010              # no torque command for 10 ms of robot time -> damping only
  damping: 40.0                 # N m s / rad, every joint, while the watchdog holds

world: flat                     # config/world/NAME.yaml (flat, bridge) or a world file; also --world

# Contact settings of the lab's Gazebo model (docs/robot_model.md).
contact:
  foot:     {mu: 1.0, kp: 1.0e6, kd: 100.0}
  lowerleg: {mu: 1.0, kp: 1.0e6, kd: 100.0}
  other:    {mu: 1.5, kp: 1.0e6, kd: 100.0}
  # The robot's own bodies collide too (two legs; a lower leg and the trunk),
  # with the settings above: a walk that brushes one leg past another falls
  # over it on the real robot. hyq/sim/ground_truth reports them
  # (self_contact_links) and the scenarios count them (self_contacts).
  self_collision: true

initial_posture: {name: home}   # config/robot/postures.yaml; a field given here replaces the posture's

# The robot's imperfections (sim/include/hyq/sim/robot_io.hpp), all seeded
# by `seed`. Sensor errors are off by default, on with noise.enabled=true;
# the figures here are those of a legged robot's sensors: absolute joint
# encoders with rates from differentiation, and a MEMS IMU with its own
# orientation filter (gyro bias about 2000 deg/h, a poor one).
# config/sim_realistic.yaml is HyQ's profile (docs/realistic_robot.md).
seed: 1
noise:
  enabled: false
  scale: 1.0                    # every noise, bias and drift figure below times this
  encoder_q_std: 0.001          # rad
  encoder_qd_std: 0.05          # rad/s, white on the true rate (when not differentiated)
  encoder_counts_per_rev: 0     # 0: no quantisation
  encoder_velocity: {differentiate: false, filter_hz: 0}   # the driver's backward difference, low-passed
  gyro_std: 0.005               # rad/s, one sample
  gyro_bias: [0.01, -0.008, 0.006]     # rad/s, at start
  gyro_bias_walk: 0.0           # rad/s/sqrt(s)
  accel_std: 0.05               # m/s^2, one sample
  accel_bias: [0.05, -0.04, 0.03]      # m/s^2, at start
  accel_bias_walk: 0.0          # m/s^2/sqrt(s)
  orientation_std: 0.002        # rad, white, on the IMU's own orientation estimate
  # its filter's drift: roll/pitch a Gauss-Markov error, yaw unbounded
  orientation_drift: {tilt_std: 0.0, tilt_time_constant_s: 10.0, yaw_rate: 0.0, yaw_walk: 0.0}
  torque: {noise_std: 0.0, offset_std: 0.0, scale_error_std: 0.0}   # N m, N m, fraction; offsets and gains drawn per joint
imu_has_orientation: true
imu_mount: {position: [0.0, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}   # the IMU frame in the base frame (m, rad); sent with every sample

actuators:
  bandwidth_hz: 0.0             # torque tracking as a first-order lag; 0: ideal
  limit_velocity: false         # the URDF's joint velocity limits, as a valve's flow limit

model_error:                    # the simulated robot differs from the controllers' URDF
  payload_mass_kg: 0.0          # a point mass on the trunk
  payload_position: [0.0, 0.0, 0.0]   # m, base frame
  link_mass_error: 0.0          # each body's mass and inertia times 1 + U(-e, e)
