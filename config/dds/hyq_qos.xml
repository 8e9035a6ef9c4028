<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS 2.9 profiles of the HyQ system. Every participant, writer and reader
  is created from a profile named here; code only names the profiles
  (components/runtime/include/hyq/runtime/topics.hpp). A deployment changes
  transports or QoS by editing or replacing this file (the command line's qos-file option), never by
  recompiling.

  Families of topics:
    robot.*     hyq/robot/joint_state, hyq/robot/imu          1 kHz, swappable backend
    command.*   hyq/robot/torque_command                      1 kHz, swappable impedance
    estimate.*  hyq/estimator/base_state                      1 kHz, swappable estimator
    control.*   hyq/balancer/*, hyq/motion/command            250 Hz, swappable
    truth.*     hyq/sim/ground_truth                          1 kHz, simulator only
    event.*     hyq/sim/disturbance, hyq/sim/control          on demand
    status.*    hyq/system/status                             2 Hz, keyed by process
  *.record.reader: the recorder's readers: same contract, deep history so a
  recorder that lags a little loses nothing.
  *.stream.reader: readers that need every sample, or one of a given stamp
  (the estimator integrates each one; the balancer and the motion generator
  pick the base state of their step's stamp; the impedance schedules each
  reference): the same contract with a deep history, so a reader off the
  lockstep critical path that falls behind on a loaded machine (the
  estimator without a balancer waiting for it) catches up and loses nothing.

  The periodic streams are BEST_EFFORT: a control loop wants the newest
  sample, never a resent old one, and on one host data sharing delivers every
  sample anyway (a reader loses samples only if it falls a whole writer
  history behind). Measured on the 2-core CI machine, the lockstep round trip
  joint state -> torque command: RELIABLE 151 us median, BEST_EFFORT 94 us.
  Events and status are RELIABLE.

  The swappable streams' plain readers (robot, command, estimate, control
  .reader) keep 16 samples, not 1: Fast DDS 2.9's KEEP_LAST history evicts
  its oldest sample, from any writer, before it applies EXCLUSIVE ownership,
  so at depth 1 a weaker standby's samples replaced the owner's before they
  were taken (the simulator went 15 022 steps without a command). 16 holds a
  few periods of the owner's and of several standbys'.

  Writers' ownership strength here is the default; a process instance takes
  its own with `dds.ownership_strength` in its YAML or `strength` on its
  command line (the strongest live writer is the one every reader hears).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hyq_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hyq_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
      </transport_descriptor>
    </transport_descriptors>

    <!-- One host or several: shared memory between processes of a host
         (plus data sharing for the plain topic types), UDP between hosts. -->
    <participant profile_name="hyq" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hyq_shm</transport_id>
          <transport_id>hyq_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Between hosts only (e.g. the network-namespace tests): UDP. -->
    <participant profile_name="hyq.udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hyq_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- ===== robot: joint state and IMU ===== -->
    <data_writer profile_name="robot.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>30000000</nanosec></announcement_period>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="robot.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="robot.stream.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="robot.record.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== command: torque command ===== -->
    <data_writer profile_name="command.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>30000000</nanosec></announcement_period>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="command.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="command.record.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== estimate: base state ===== -->
    <data_writer profile_name="estimate.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>30000000</nanosec></announcement_period>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="estimate.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="estimate.stream.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="estimate.record.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== control: impedance reference, balancer state, motion command (250 Hz) ===== -->
    <data_writer profile_name="control.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>250</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>30000000</nanosec></announcement_period>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="control.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="control.stream.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="control.record.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== truth: simulator ground truth ===== -->
    <data_writer profile_name="truth.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="truth.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== event: disturbance, sim control ===== -->
    <!-- KEEP_ALL: events are sent ahead (a scenario's whole force ramp at once)
         and none may be lost -->
    <data_writer profile_name="event.writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="event.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- ===== progress: how far each follower of a lockstep backend has read
         (docs/lockstep.md), one instance per process, 20 Hz of robot time.
         KEEP_LAST: a write never blocks on a slow reader; the simulator keeps
         each follower's newest. Not recorded. ===== -->
    <data_writer profile_name="progress.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="progress.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- ===== status: one instance per process, last value kept for late joiners ===== -->
    <!-- 100 deep: a reader that stalls (the recorder) loses none of the last
         50 s; a late joiner gets them, and its own depth keeps the newest -->
    <data_writer profile_name="status.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="status.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- the recorder: every status of a process (2 Hz) over a stall of the
         recorder of up to 50 s, where a monitor needs only the latest -->
    <data_reader profile_name="status.record.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
