# hyq_balancer as the paper gives it: the feedforward of eq. 20
# (K_B q_ddot_bal + gravity compensation) and no estimate of an external
# moment. The baseline of the *_paper scenarios, beside balancer.yaml's
# inverse-dynamics feedforward and momentum observer (docs/paper_comparison.md).
extends: balancer.yaml
feedforward: paper
external_moment:
  observer_bandwidth: 0.0
