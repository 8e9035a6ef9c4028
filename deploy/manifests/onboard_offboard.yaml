# Deployment manifest (hyq_launch, components/launcher/include/hyq/launcher/manifest.hpp):
# the Ninja walk on two computers in real time, joined over UDP (profile
# hyq.udp). Onboard, on the robot's computer: the robot (here the simulator;
# the real robot's driver in its place) with the 1 kHz joint impedance and the
# state estimator. Offboard: the balancer and the motion generator at 250 Hz,
# and the recorder.
#   robot$   build/bin/hyq_launch deploy/manifests/onboard_offboard.yaml --host onboard
#   laptop$  build/bin/hyq_launch deploy/manifests/onboard_offboard.yaml --host offboard
# (or each as a service: deploy/systemd/hyq-host@.service), in either order.
# The simulator starts paused; the offboard hyq_sim_control resumes it once
# every process of both hosts has reported its status (a real robot: on its
# crane until then), and the walk starts once the estimator has converged.
# Stop the offboard host first only with the robot safe: the joint impedance
# then falls back to its standing posture. Relative config paths are in
# config/; both computers need the same build.
domain: 42                      # one of its own per robot on a shared network (0 is ROS 2's)
# Discovery by multicast; on a network that drops it (Wi-Fi, a router between
# the hosts), one of (README, "Discovery"):
# discovery: {peers: [10.0.0.1, 10.0.0.2]}
# discovery: {server: {host: onboard, address: 10.0.0.1, port: 11811}}
hosts:
  onboard:
    profile: hyq.udp
    processes:
      - executable: hyq_joint_impedance
        set: {standing_posture: bridge_start}
        nice: -10
        rt_priority: 60
      - executable: hyq_estimator
        nice: -5
        rt_priority: 50
      - executable: hyq_sim
        args: [--realtime, --world, bridge]
        set:
          start_paused: true          # until hyq_sim_control resumes it, everything being up
          initial_posture: bridge_start   # config/robot/postures.yaml
        nice: -10
        rt_priority: 60
  offboard:
    profile: hyq.udp
    processes:
      - executable: hyq_recorder     # trace-DATE.mcap in the working directory (or args: [-o, FILE])
        nice: 5
      - executable: hyq_balancer
        nice: -5
        rt_priority: 50
      - executable: hyq_motion_generator
        config: motion/ninja_walk.yaml
        nice: -5
        rt_priority: 40
      - executable: hyq_sim_control  # ends once it has resumed the simulator
        args: [resume, --timeout, "600", --wait-for,
               "hyq_joint_impedance,hyq_estimator,hyq_sim,hyq_recorder,hyq_balancer,hyq_motion_generator"]
