# hyq_estimator: base, CoM and contacts from the joint encoders and the IMU
# (components/estimator/include/hyq/estimator/params.hpp explains each value).
# Process noises are densities, measurement noises per-sample deviations;
# tuned for the sensor noise of config/sim.yaml with a margin for the real robot.
urdf: robot/hyq.urdf
max_dt_s: 0.05                  # a longer gap in the stream re-initialises the filter
subtract_joint_damping: true    # the simulator reports the torque before the URDF damping

orientation:
  use_imu_orientation: true     # HyQ's IMU gives its own orientation
  imu_orientation_kp: 4.0       # 1/s, complementary filter towards it
  imu_orientation_ki: 4.0       # 1/s^2, gyro-bias estimate against it
  copy_imu_orientation: false
  kp: 2.0                       # without IMU orientation: gravity direction correction, 1/s
  ki: 1.0
  gravity_tolerance: 0.2
  gravity_settle_s: 0.1         # s after a change of the contact set before gravity is used again
  accel_compensation_time_constant_s: 0.05
  foothold_yaw_kp: 2.0
  foothold_yaw_ki: 1.0
  foothold_settle_time_s: 0.05
  max_gyro_bias: 0.2            # rad/s
  bias_learning_max_rate: 0.5   # rad/s: the bias is learnt only while the base turns slower
  # The first 0.5 s standing (three feet or more; the balancer not yet
  # running): every correction 5x faster (kp x 5, ki x 25), to learn the gyro bias first.
  alignment: {duration_s: 0.5, gain_factor: 5.0}

kalman:                         # Bloesch et al. 2013 without the orientation in the state
  accel_noise: 0.01             # m/s^2/sqrt(Hz) (the simulator's sensor alone: 0.0016)
  accel_bias_noise: 0.001       # m/s^2/sqrt(s)
  foot_drift_noise: 0.002       # m/sqrt(s), a stance foot
  swing_foot_noise: 1.0         # m/sqrt(s), a swing foot
  kinematics_noise: 0.005       # m, foot position from the leg kinematics
  odometry_velocity_noise: 0.05 # m/s, one foot's leg-odometry base velocity

contact:                        # on the estimated vertical ground force, with hysteresis
  force_on_n: 80.0              # HyQ: ~210 N per foot on four feet, ~420 N on two
  force_off_n: 40.0
foot_radius: 0.02175
foot_rolling_compensation: true   # stance foot centres move with foot_radius * (omega_shank x e_z) (params.hpp)

convergence:
  time_s: 0.5
  position_var: 1.0e-4          # m^2, base relative to the stance footholds
  velocity_var: 1.0e-3          # m^2/s^2
# The CoM's offset from the model's, from the centre of pressure while
# converged and standing still on three feet or more (a payload, a model error).
com_offset:
  time_constant_s: 2.0
  max_speed_mps: 0.05           # still: base speed and rotation rate below these
  max_rate_rps: 0.2
  min_load_fraction: 0.8        # ... and the feet carry this much of the weight
  max_offset_m: 0.05
