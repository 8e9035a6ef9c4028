# Deployment manifest (hyq_launch, components/launcher/include/hyq/launcher/manifest.hpp):
# the Ninja walk (scenario ninja_walk) on one computer in real time, every
# process on the default `hyq` profile (shared memory and data sharing
# between them, UDP to anything else on the domain).
#   build/bin/hyq_launch deploy/manifests/local.yaml --host local --log-dir /tmp/hyq-logs
# The simulator starts paused; hyq_sim_control resumes it once every process
# has reported its status, and the walk starts once the estimator has
# converged. Relative config paths are in config/.
domain: 42                      # one of its own per robot on a shared network (0 is ROS 2's)
hosts:
  local:
    profile: hyq
    processes:
      # the control path first when the cores are busy (as in the scenario files)
      - executable: hyq_recorder     # trace-DATE.mcap in the working directory (or args: [-o, FILE])
        nice: 5
      - executable: hyq_joint_impedance
        nice: -10
        rt_priority: 60
        set: {standing_posture: bridge_start}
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
          start_paused: true          # until hyq_sim_control resumes it, everything being up
          initial_posture: bridge_start   # config/robot/postures.yaml
      - executable: hyq_sim_control  # ends once it has resumed the simulator
        args: [resume, --wait-for, "hyq_recorder,hyq_joint_impedance,hyq_estimator,hyq_balancer,hyq_motion_generator,hyq_sim"]
