# balance_noise: `balance` with the sensor noise and bias of
# config/sim.yaml on. The rest is balance.yaml's (`extends`: mappings merge,
# process entries merge by executable or name).
extends: balance.yaml
name: balance_noise
processes:
  - executable: hyq_sim
    set: {noise.enabled: true}
