# Scenario `ninja_walk`: the Ninja walk along the bridge (paper
# §IV, Fig. 3), hyq/motion_generator/line_walk.hpp. The trunk travels
# distance_m: from the start posture (front feet at the bridge's start, the
# rearmost foot 0.92 m behind it) until every foot is on the far platform.
urdf: robot/hyq.urdf
lockstep_wait_s: 0.2          # with a lockstep backend: wait this long for the base and joint states of a step
preview: {dt_s: 0.008, samples: 128}
walk:
  distance_m: 2.5
  step_m: 0.2                 # trunk travel per MoveAlongLine; every foot moves 2 x this per cycle
  first_pair: RF_LH           # LiftOff14 first
  foot_x_base: {front: 0.3435, hind: -0.3435}   # middle of each foot's stroke, base frame
  lateral_offset_m: 0.015     # left feet +, right feet - from the line: on the 6 cm top
  max_lateral_correction_m: 0.01
  # a swing foot lands at least this far ahead of the other foot of its end:
  # side by side, 3 cm apart, the two feet (4.35 cm spheres) would overlap,
  # and the walk's last, shorter step put them so
  min_stagger_m: 0.06
  # balanced on first_pair, the others held down. Short: while the held feet
  # share the load with the balanced pair the law reads their support as a
  # push and the hip drifts (docs/line_walk.md)
  full_stance: {duration_s: 0.05, hold_depth_m: 0.01}
  # spread: how far the swing feet move out from the line, so that a swing
  # leg riding the trunk's roll clears the stance leg it passes
  lift_off: {duration_s: 0.6, lift_m: 0.06, spread_m: 0.10}
  balanced: {max_L: 1.0, max_L_dot: 6.0, max_com_line_distance_m: 0.006, hold_s: 0.1, timeout_s: 4.0}
  move_along_line: {duration_s: 1.5, tolerance_m: 0.01, timeout_s: 1.0}
  # pass_wide: in across the walk over the path's last part, once past the
  # other foot of its end
  line_intersection: {duration_s: 0.8, clearance_m: 0.02, pass_wide: true}
  # hold_depth_m: a landed foot is held this far below where it touched. A
  # deeper press (the estimator sees a contact only at 80 N) reads as a push
  # to the balanced pair's law during the wait on four feet (align)
  touch_down: {duration_s: 0.5, depth_m: 0.03, timeout_s: 1.0, hold_depth_m: 0.005}
  align: {duration_s: 0.4, max_shift_m: 0.05}   # then along the stance line to where the next pair's line crosses it
