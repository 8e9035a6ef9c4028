extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_push4
processes:
  - executable: hyq_sim
    set: {noise.enabled: true}
timeline:
  - at_random_s: [1.0, 40.0]
    disturbance: {body: trunk, force: [0.0, 4.0, 0.0], duration_s: 2.0, random_sign: true}
