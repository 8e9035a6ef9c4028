extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_bw20
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, actuators.bandwidth_hz: 20.0}
