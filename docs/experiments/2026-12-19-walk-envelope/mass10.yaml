extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_mass10
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, model_error.payload_mass_kg: 10.0}
