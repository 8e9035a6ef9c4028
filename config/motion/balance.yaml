# Scenario `balance`: stand, lift LF-RH and balance on RF-LH for
# 60 s, put them down, then the same on the other pair.
urdf: robot/hyq.urdf
lockstep_wait_s: 0.2          # with a lockstep backend: wait this long for the base and joint states of a step
preview: {dt_s: 0.008, samples: 128}
phases:
  - {kind: full_stance, duration_s: 1.0}
  - {kind: lift_off, pair: RF_LH, duration_s: 1.0, swing_lift_m: 0.10}
  - {kind: balance, pair: RF_LH, duration_s: 60.0}
  - {kind: touch_down, pair: RF_LH, duration_s: 1.0}
  - {kind: full_stance, duration_s: 2.0}
  - {kind: lift_off, pair: LF_RH, duration_s: 1.0, swing_lift_m: 0.10}
  - {kind: balance, pair: LF_RH, duration_s: 60.0}
  - {kind: touch_down, pair: LF_RH, duration_s: 1.0}
  - {kind: full_stance, duration_s: 1.0}
