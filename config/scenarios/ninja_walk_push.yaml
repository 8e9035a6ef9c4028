# ninja_walk_push: ninja_walk_robust's noise and a 5 N lateral push
# for 2 s, with the walk's push handling: the balancer of
# balancer_walk.yaml and the walk of motion/ninja_walk_push.yaml. Not in the
# test suite: it passes about half of its seeds (a 5 N push needs more of the
# stance HAA's range than the posture leaves;
# docs/experiments/2026-12-14-push-robustness.md).
extends: ninja_walk_robust.yaml
name: ninja_walk_push
processes:
  - executable: hyq_balancer
    config: balancer_walk.yaml
  - executable: hyq_motion_generator
    config: motion/ninja_walk_push.yaml
timeline:
  - at_random_s: [1.0, 40.0]
    disturbance: {body: trunk, force: [0.0, 5.0, 0.0], duration_s: 2.0, random_sign: true}
