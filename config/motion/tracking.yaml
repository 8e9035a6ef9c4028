# Scenario `tracking` (the paper's Fig. 5): trunk lowered to about
# 0.47 m, swing legs wide open, then a y_h reference of fast ramps, slow
# ramps and a sine (phase time in s, y_h relative to its lift-off value, rad).
urdf: robot/hyq.urdf
lockstep_wait_s: 0.2          # with a lockstep backend: wait this long for the base and joint states of a step
preview: {dt_s: 0.008, samples: 128}
phases:
  - {kind: full_stance, duration_s: 1.0}
  - {kind: lift_off, pair: RF_LH, duration_s: 3.0, swing_lift_m: 0.10, swing_spread_m: 0.12, trunk_l_offset_m: -0.13}
  - kind: balance
    pair: RF_LH
    duration_s: 52.0
    y_h: [[3, 0.0], [3.5, 0.1], [8, 0.1], [8.5, -0.1], [13, -0.1], [13.5, 0.0],      # fast ramps
          [18, 0.0], [21, 0.1], [26, 0.1], [29, -0.1], [34, -0.1], [37, 0.0]]        # slow ramps
    sine: {amplitude: 0.08, frequency_hz: 0.25, start_s: 40.0, end_s: 52.0}
