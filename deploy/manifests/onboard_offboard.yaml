# Deployment manifest (hyq_launch, components/launcher/include/hyq/launcher/manifest.hpp):
# the Ninja walk on two computers in real time, joined over UDP (profile
# hyq.udp). Onboard, on the robot's computer: the robot (here the simulator;
# the real robot's driver in its place) with the 1 kHz joint impedance and the
# state estimator. Offboard: the balancer and the motion generator at 250 Hz,
# and the recorder.
#   robot$   build/bin/hyq_launch deploy/manifests/onboard_offboard.yaml --host onboard
#   laptop$  build/bin/hyq_launch deploy/manifests/onboard_offboard.yaml --host offboard
# (or each as a service: deploy/systemd/hyq-host@.service). The robot stands
# on the joint impedance until the balancer answers; the walk starts once
# the estimator has converged.
domain: 0
hosts:
  onboard:
    profile: hyq.udp
    processes:
      - executable: hyq_joint_impedance
        set: {standing_posture: [0.3309, 0.9152, -1.3624, 0.3208, 0.5659, -1.4225, 0.3309, -0.9152, 1.3624, 0.3208, -0.5659, 1.4225]}
        nice: -10
        rt_priority: 60
      - executable: hyq_estimator
        nice: -5
        rt_priority: 50
      - executable: hyq_sim
        args: [--realtime, --world, bridge]
        set:
          initial_posture:
            base_position: [-0.4735, 0.0032, 1.1905]
            base_orientation: [1.0, 0.0, 0.0, 0.0]
            q: [0.3309, 0.9152, -1.3624, 0.3208, 0.5659, -1.4225, 0.3309, -0.9152, 1.3624, 0.3208, -0.5659, 1.4225]
        nice: -10
        rt_priority: 60
  offboard:
    profile: hyq.udp
    processes:
      - executable: hyq_recorder
        args: [-o, hyq-onboard-offboard.mcap]
        nice: 5
      - executable: hyq_balancer
        nice: -5
        rt_priority: 50
      - executable: hyq_motion_generator
        config: motion/ninja_walk.yaml
        nice: -5
        rt_priority: 40
