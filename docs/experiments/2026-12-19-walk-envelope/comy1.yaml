extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_comy1
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, model_error.payload_mass_kg: 5.0, model_error.payload_position: [0.0, 0.01, 0.0]}
