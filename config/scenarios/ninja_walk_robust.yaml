# ninja_walk_robust: the Ninja walk (ninja_walk.yaml) with the
# simulator's sensor noise and bias on (config/sim.yaml) and a lateral push
# for 2 s at a moment drawn from the seed, either way; run for ten seeds by
# the test suite (scenario.ninja_walk_robust.seedN). The push is 2 N: a 5 N
# push needs more of the stance HAA's range than the in-line posture leaves
# (docs/balance_controller.md, "Why 5 N is at the edge"; the measurements in
# docs/experiments/2026-12-14-push-robustness.md).
# The rest is ninja_walk.yaml's.
extends: ninja_walk.yaml
name: ninja_walk_robust
processes:
  - executable: hyq_sim
    set: {noise.enabled: true}

timeline:
  - at_random_s: [1.0, 40.0]
    disturbance: {body: trunk, force: [0.0, 2.0, 0.0], duration_s: 2.0, random_sign: true}
