# hyq_joint_impedance: the 1 kHz joint-impedance controller.
urdf: robot/hyq.urdf

# Held with no reference yet, and its gains. A posture's name
# (config/robot/postures.yaml) or 12 joint angles.
standing_posture: home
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

# When a reference applies (deterministic whatever the delivery timing): one
# stamped s drives the joint states from s + delay_s on. The producer's
# period tells when the next one is due; with a lockstep backend the
# impedance waits (at most lockstep_wait_s, wall time) for a due reference.
reference_timing:
  delay_s: 0.001
  period_s: 0.004             # the balancer: every 4th joint state
  lockstep_wait_s: 0.2
