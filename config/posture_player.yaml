# hyq_posture_player: scripted trunk postures as impedance references
# (hyq/scenario/posture_script.hpp). This default holds the nominal posture;
# scenarios give their own scripts (config/posture/).
urdf: robot/hyq.urdf
nominal_posture: home  # config/robot/postures.yaml, or 12 joint angles
kp: [400, 400, 400,  400, 400, 400,  400, 400, 400,  400, 400, 400]   # N m / rad
kd: [12, 12, 12,  12, 12, 12,  12, 12, 12,  12, 12, 12]               # N m s / rad
decimation: 4          # one reference every 4th joint state: 250 Hz, like the balancer
start_after_s: 0.5     # script time 0 is this long after the first joint state
keyframes:
  - {t: 0.0}
