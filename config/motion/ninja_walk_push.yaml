# The Ninja walk with the push handling (scenario ninja_walk_push): the walk
# of ninja_walk.yaml with what riding out a 3-5 N push needs (docs/line_walk.md,
# "Push handling"). Not the default: with it the pushed runs' feet land
# closer to the top's edge.
extends: ninja_walk.yaml
walk:
  max_foothold_offset_m: 0.022  # 8 mm inside the top's edge: room for a landing error
  # The trunk heads along the walk (no drift of its yaw from step to step),
  # turned towards the stance pair during each MoveAlongLine and back for the
  # line intersection: the stance hips come 19 mm closer to the line, which
  # keeps their HAA ~0.02 rad further from the adduction stop
  heading: {hold: true, stance_yaw_rad: 0.05}
  lift_off: {spread_when_clear: true}   # up first, out once 1 cm clear of the top
  # the swing feet go to their footholds, and the pair changes, only once
  # "balanced" after a push's first swing of the hip
  move_along_line: {wait_balanced: true}
  align: {wait_balanced: true}
