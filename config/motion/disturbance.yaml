# Scenario `disturbance`: lift LF-RH and balance on RF-LH for as
# long as the scenario runs.
urdf: robot/hyq.urdf
lockstep_wait_s: 0.2          # with a lockstep backend: wait this long for the base and joint states of a step
preview: {dt_s: 0.008, samples: 128}
phases:
  - {kind: full_stance, duration_s: 1.0}
  - {kind: lift_off, pair: RF_LH, duration_s: 1.0, swing_lift_m: 0.10}
  - {kind: balance, pair: RF_LH, duration_s: 1000.0}
