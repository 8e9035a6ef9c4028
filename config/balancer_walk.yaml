# hyq_balancer for the Ninja walk under pushes (scenario ninja_walk_push): balancer.yaml with
# what a walk on the in-line posture needs to ride out a push (docs/line_walk.md,
# "Push handling"). There the stance HAA joints stand only 0.04-0.12 rad from
# their 0.436 rad adduction stop, and a 5 N push at the trunk asks the hip for
# a swing of about that size.
extends: balancer.yaml

# 2.5 / T_c instead of 2 / T_c: the hip answers a push sooner, so less angular
# momentum builds up before it does (the peak hip swing of a 5 N step in the
# linear model of docs/balance_controller.md falls from 0.157 to 0.131 rad).
# 3 / T_c fails the walk without a push.
pole_factor: 2.5

external_moment:
  # 4/s instead of 2/s: the estimate is there in ~0.5 s of a 2 s push
  # (faster observers: docs/experiments/2026-12-14-push-robustness.md)
  observer_bandwidth: 4.0
  # The hip holds the offset that carries the estimated moment (y_c +
  # M/(m g G_v), ~0.05 rad for 5 N) instead of leaning the whole robot: when
  # the push stops, the hip returns to its reference instead of swinging as
  # far the other way (the other stance leg's HAA to its stop).
  hip_share: 1.0
  max_hip_offset_rad: 0.1
  # a push outlasts a change of stance pair: the new pair starts with the estimate
  keep_across_pairs: true
