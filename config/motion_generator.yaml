# hyq_motion_generator: the motion's phases (hyq/motion_generator/motion_generator.hpp).
# This default: stand, lift LF-RH and balance on RF-LH for 10 s, touch down.
urdf: robot/hyq.urdf
lockstep_wait_s: 0.2          # with a lockstep backend: wait this long for the base and joint states of a step
preview:
  dt_s: 0.008                 # 128 samples: 1.02 s, about 4 T_c
  samples: 128
phases:
  - {kind: full_stance, duration_s: 1.0}
  - {kind: lift_off, pair: RF_LH, duration_s: 1.0, swing_lift_m: 0.10}
  - {kind: balance, pair: RF_LH, duration_s: 10.0}
  - {kind: touch_down, pair: RF_LH, duration_s: 1.0}
  - {kind: full_stance, duration_s: 1.0}
