extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_delay3
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, lockstep.command_delay_steps: 3}
