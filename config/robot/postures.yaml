# HyQ's named postures: the base pose (world; orientation w x y z) and the 12
# joint angles (rad, lf_haa lf_hfe lf_kfe rf_* lh_* rh_*). Any key that takes
# a posture (initial_posture, standing_posture, nominal_posture) takes a name
# from this file.

# The home posture, standing slightly above flat ground (the feet ~2.5 cm up).
home:
  base_position: [0.0, 0.0, 0.62]
  base_orientation: [1.0, 0.0, 0.0, 0.0]
  q: [-0.2, 0.75, -1.5,  -0.2, 0.75, -1.5,  -0.2, -0.75, 1.5,  -0.2, -0.75, 1.5]

# Four feet in line on the bridge world's start platform (top at z = 0.6),
# front feet at the bridge's start, legs adducted; the first stance pair's
# feet (RF, LH) 0.2 m ahead of the others'. The trunk stands 3.2 mm left of
# the feet's centre line, so that the CoM is over the first pair's line
# (which crosses the CoM's x at y = +4.1 mm): balancing starts with the CoM on
# its line (docs/line_walk.md). Computed with
#   hyq_model ik --base -0.4735 0.0032 1.19 0 0 0 --feet -0.23 0.015 0.62175 \
#     -0.03 -0.015 0.62175 -0.717 0.015 0.62175 -0.917 -0.015 0.62175
# and dropped from 0.5 mm above.
bridge_start:
  base_position: [-0.4735, 0.0032, 1.1905]
  base_orientation: [1.0, 0.0, 0.0, 0.0]
  q: [0.3309, 0.9152, -1.3624, 0.3208, 0.5659, -1.4225, 0.3309, -0.9152, 1.3624, 0.3208, -0.5659, 1.4225]
