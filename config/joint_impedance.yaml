# hyq_joint_impedance: the 1 kHz joint-impedance controller.
urdf: robot/hyq.urdf
joints: [lf_haa_joint, lf_hfe_joint, lf_kfe_joint, rf_haa_joint, rf_hfe_joint, rf_kfe_joint,
         lh_haa_joint, lh_hfe_joint, lh_kfe_joint, rh_haa_joint, rh_hfe_joint, rh_kfe_joint]
feet: [lf_foot, rf_foot, lh_foot, rh_foot]

# Held with no reference yet (HyQ's home posture) and its gains.
standing_posture: [-0.2, 0.75, -1.5,  -0.2, 0.75, -1.5,  -0.2, -0.75, 1.5,  -0.2, -0.75, 1.5]
kp_default: [400, 400, 400,  400, 400, 400,  400, 400, 400,  400, 400, 400]   # N m / rad
kd_default: [12, 12, 12,  12, 12, 12,  12, 12, 12,  12, 12, 12]               # N m s / rad

# References asking for more than this are rejected.
kp_max: 2000.0
kd_max: 200.0
q_margin: 0.1                 # rad a q_des may exceed a joint limit (then clamped)

stale_after_s: 0.020          # reference older than 5 balancer periods: hold its posture
fallback_after_s: 0.5         # older still: back to the standing posture, over
fallback_ramp_s: 1.0

# Gravity compensation from the model as feedforward (issue 3).
gravity_compensation: false
stance_feet: [true, true, true, true]   # without a reference
