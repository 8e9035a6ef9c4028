# hyq_joint_impedance: the 1 kHz joint-impedance controller.
urdf: robot/hyq.urdf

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

# Gravity compensation from the model (robot weight over the stance feet) as
# feedforward of the standing and hold postures; a reference brings its own.
gravity_compensation: true
stance_feet: [true, true, true, true]   # without a reference
