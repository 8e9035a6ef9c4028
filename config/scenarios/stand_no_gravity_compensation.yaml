# stand_no_gravity_compensation: the stand scenario with the joint impedance
# alone, without the model's gravity compensation (the comparison for the rigid-body model).
# The rest is stand.yaml's.
extends: stand.yaml
name: stand_no_gravity_compensation
processes:
  - executable: hyq_joint_impedance
    set: {gravity_compensation: false}
