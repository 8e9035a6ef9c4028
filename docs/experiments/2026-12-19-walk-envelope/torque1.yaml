extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_torque1
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, noise.torque: {noise_std: 0.5, offset_std: 1.0, scale_error_std: 0.02}}
