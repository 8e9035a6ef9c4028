extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_noise2
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, noise.scale: 2.0}
