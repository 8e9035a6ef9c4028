# Deployment manifest (hyq_launch, components/launcher/include/hyq/launcher/manifest.hpp):
# the Ninja walk (scenario ninja_walk) on one computer in real time, every
# process on the default `hyq` profile (shared memory and data sharing
# between them, UDP to anything else on the domain).
#   build/bin/hyq_launch deploy/manifests/local.yaml --host local --log-dir /tmp/hyq-logs
# The simulator steps once the joint impedance is matched; the walk starts
# once the estimator has converged and the balancer answers.
domain: 0
hosts:
  local:
    profile: hyq
    processes:
      # the control path first when the cores are busy (as in the scenario files)
      - executable: hyq_recorder
        args: [-o, /tmp/hyq-local.mcap]
        nice: 5
      - executable: hyq_joint_impedance
        nice: -10
        rt_priority: 60
        set: {standing_posture: [0.3309, 0.9152, -1.3624, 0.3208, 0.5659, -1.4225, 0.3309, -0.9152, 1.3624, 0.3208, -0.5659, 1.4225]}
      - executable: hyq_estimator
        nice: -5
        rt_priority: 50
      - executable: hyq_balancer
        nice: -5
        rt_priority: 50
      - executable: hyq_motion_generator
        config: motion/ninja_walk.yaml
        nice: -5
        rt_priority: 40
      - executable: hyq_sim
        nice: -10
        rt_priority: 60
        args: [--realtime, --world, bridge]
        set:
          initial_posture:
            base_position: [-0.4735, 0.0032, 1.1905]
            base_orientation: [1.0, 0.0, 0.0, 0.0]
            q: [0.3309, 0.9152, -1.3624, 0.3208, 0.5659, -1.4225, 0.3309, -0.9152, 1.3624, 0.3208, -0.5659, 1.4225]
