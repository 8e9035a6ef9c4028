extends: ../../../config/scenarios/ninja_walk_robust.yaml
name: env_mu06
processes:
  - executable: hyq_sim
    set: {noise.enabled: true, contact.foot.mu: 0.6}
