extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_delay4
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, lockstep.command_delay_steps: 4}
