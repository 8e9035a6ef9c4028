extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_torque2
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, noise.torque: {noise_std: 1.0, offset_std: 2.0, scale_error_std: 0.04}}
