# hyq_balancer: the balance controller (paper §III-IV, docs/balance_controller.md).
urdf: robot/hyq.urdf
period_s: 0.004               # 250 Hz on the joint-state stamps
max_base_state_age_s: 0.02    # older: the last reference is repeated (balancing) or the posture held
joint_velocity_filter_hz: 0.0   # encoder rates low-passed (two first-order stages) at 1 kHz; 0 = off
                                # (its lag destabilises the balance)
lockstep_wait_s: 0.2          # with a lockstep backend: wait this long for the inputs of a step
motion_command:               # a command stamped s applies from s + delay_s; one every period_s
  delay_s: 0.001
  period_s: 0.004

# Virtual velocities from the measured v by weighted least squares (the
# estimator's base twist counts more than the noisy encoder rates); all
# three 0: eqs. (2) and (5) from the stance legs' encoder rates.
velocity_estimate:
  sigma_base_linear: 0.005      # m/s   (the estimator's, measured: ~3 mm/s RMS)
  sigma_base_angular: 0.005     # rad/s (gyro)
  sigma_joint_rate: 0.05        # rad/s (differentiated encoders)

# External moment about the support line (a constant push): estimated by a
# momentum observer (L_dot = -m g d + M) and included in L_dot, so the robot
# carries it by leaning as a whole instead of bending its hip.
external_moment:
  observer_bandwidth: 2.0       # 1/s, both observer poles; 0 = off
  max_n_m: 50.0                 # the estimate is clamped to +-this

# At a change of stance pair (a walk's lift-off), tau_ff blends from the old
# pair's to the new pair's over this long; 0 = an abrupt switch (the paper).
load_transfer_s: 0.15

# All four closed-loop poles at -p (docs/balance_controller.md §2): p = pole_factor / T_c when
# pole_factor > 0, else p = pole [1/s].
pole: 7.5
pole_factor: 2.0          # p = 2 / T_c: ~3 % overshoot of a previewed step, torques within the limits

# Postures that cannot balance are refused (mode REFUSED), never divided by.
refuse:
  min_abs_G_v: 0.001          # m/rad
  min_T_c2: 0.0001            # s^2
  min_foot_distance: 0.1      # m
  min_leg_inverse_condition: 0.02

# tau_ff: inverse_dynamics (the joint torques that realise eq. 23's virtual
# forces, gravity included) or paper (K_B q_ddot_bal + gravity compensation, eq. 20).
feedforward: inverse_dynamics

gains:                        # joint impedance tracking q_vip, q_dot_vip (eq. 20), per leg joint haa, hfe, kfe
  kp_stance: [400, 400, 400]
  kd_stance: [12, 12, 12]
  kp_swing: [400, 400, 400]
  # A swing leg's joint inertia is its own links' only (KFE ~0.035 kg m^2):
  # with kd 12 the damping's crossover kd/I lies near 60 Hz, past a hydraulic
  # torque loop's bandwidth, and a 2 ms command delay makes the lifted leg
  # oscillate (docs/realistic_robot.md). About critical damping for kp 400.
  kd_swing: [8, 8, 4]
  kb_stance: [1.0, 1.0, 0.5]  # K_B, for feedforward: paper
  kb_swing: [0.2, 0.2, 0.1]

motion:                       # PD of the motion coordinates y_m: s, l, pitch, yaw, 6 swing joints
  kp: [100, 100, 100, 100, 100, 100, 100, 100, 100, 100]
  kd: [20, 20, 20, 20, 20, 20, 20, 20, 20, 20]
