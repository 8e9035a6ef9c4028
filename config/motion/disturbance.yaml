# Scenario `disturbance` (issue 5): lift LF-RH and balance on RF-LH for as
# long as the scenario runs.
urdf: robot/hyq.urdf
preview: {dt_s: 0.008, samples: 128}
phases:
  - {kind: full_stance, duration_s: 1.0}
  - {kind: lift_off, pair: RF_LH, duration_s: 1.0, swing_lift_m: 0.10}
  - {kind: balance, pair: RF_LH, duration_s: 1000.0}
