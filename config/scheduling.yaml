# How the scenario runner schedules each process it starts, unless the
# scenario's entry for it says otherwise: nice, SCHED_FIFO rt_priority (1..99;
# best effort, realtime runs only) and the CPUs it may run on.
# The control path first when the cores are busy, all of it on CPU 1 and the
# recorder on CPU 0: a stall of the machine then stops the whole loop at once,
# and the simulator's schedule slips instead of the controllers falling behind it.
hyq_recorder:         {nice: 5,   rt_priority: 20, cpus: [0]}
hyq_sim:              {nice: -10, rt_priority: 60, cpus: [1]}
hyq_joint_impedance:  {nice: -10, rt_priority: 60, cpus: [1]}
hyq_estimator:        {nice: -5,  rt_priority: 50, cpus: [1]}
hyq_balancer:         {nice: -5,  rt_priority: 50, cpus: [1]}
hyq_motion_generator: {nice: -5,  rt_priority: 40, cpus: [1]}
hyq_posture_player:   {nice: -5,  rt_priority: 40, cpus: [1]}
