<?xml version="1.0" encoding="UTF-8"?>
<!--
  The profiles of config/dds/hyq_qos.xml for LOCKSTEP runs: the same names,
  transports, histories, reliability, ownership and data sharing, without the
  wall-clock monitors DEADLINE and LIVELINESS (a unit test keeps the two files
  otherwise identical: test/unit/runtime/qos_files_test.cpp).

  Why: in lockstep, robot time is the simulator's and not the wall clock's, so
  a wall-clock deadline or lease says nothing about the robot; the stamp-based
  watchdogs (the simulator's 10 ms of robot time, the impedance's 20 ms) do
  that job in robot time. And in Fast DDS 2.9 both monitors cost a wake-up of
  the participant's event thread on every sample written (the deadline timer
  and the liveliness assertion are rescheduled each time), which in lockstep
  is most of what a step costs: `stand` in lockstep, simulator + impedance +
  recorder on the 2-core CI machine, real-time factor 7.2 with them, 12.6
  without (medians of 4 runs).

  What lockstep gives up: a crashed (SIGKILL) strongest writer is replaced by
  the next one only when its participant's lease (3 s) runs out; a writer that
  stops cleanly is replaced at once, as in real time.

  The scenario runner gives every process this file in lockstep
  (its qos-file option). All processes of a system must use the same file: a reader
  with the real-time profiles does not match a writer with these
  (the writer offers no deadline and no lease), which the runtime reports.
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
