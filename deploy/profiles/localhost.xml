<?xml version="1.0" encoding="UTF-8" ?>
<!--
  nadc default Fast DDS profile: localhost only.
  - builtin transports off; one user transport: UDPv4 whitelisted to 127.0.0.1. No
    shared-memory transport: Fast DDS 2.9.1 reuses a SIGKILLed process's SHM port for the next
    participant with the same participant id and recreates its segment while the others keep
    writing into the old one (fixed upstream after 2.9, PR #4728), so a restarted controller
    matched but received nothing in 1 of 3 restarts here; UDP loopback was as fast (lockstep
    round trip p50 133-152 us vs 151-174 us with SHM, p99 the same).
  - no multicast at all: discovery is unicast to initial peers on 127.0.0.1, metatraffic
    unicast locators on 127.0.0.1 (an empty multicast list stops Fast DDS adding 239.255.0.1)
  - QoS of the topics: lockstep (reliable, transient-local with a history deeper than any
    run, so a reader that matched late still gets every sample: nothing is lost whatever the
    discovery order; the services also wait for their readers before step 0) and realtime (reliable keep-last with DEADLINE and LIVELINESS on control topics).
  - resource limits sized for a fleet: every keyed topic has one instance per robot, so
    max_instances = 1000 (the largest fleet a deployment serves) and max_samples = 1000 x
    max_samples_per_instance (Fast DDS requires it); lockstep keeps 100 000 steps per robot
    (5000 s at T = 50 ms) for a late reader. nadc-plant and nadc-planner refuse a robot set larger than their
    writer's max_instances; a reader that rejects a sample at a limit logs which limit.
  Every nadc participant is created from "nadc_participant" (create_participant_with_profile).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>nadc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>40</maxInitialPeersRange>
        <!-- A fleet's burst (a RobotState per robot, then its torques and diagnostics)
             overflows the default 208 KiB socket buffers: lost datagrams wait for the next
             heartbeat's repair. 100 robots x 20 s in lockstep: 208 s wall with the default,
             93 s with 1 MiB, 17 s with 4 MiB; but with 4 MiB a flood of another robot's
             samples reaches the services instead of the kernel's drop, and the realtime
             plant's period jitter under fault_flood rose from p99 1.8 ms to 6.6-11.6 ms.
             1 MiB keeps the flood harmless (the kernel caps it at net.core.rmem_max). -->
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="nadc_participant">
      <rtps>
        <name>nadc</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>nadc_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- lockstep: nothing may be lost or overwritten (the plant waits for WheelTorque k).
         No heartbeat piggyback: Fast DDS 2.9.1 sent, after each sample, a HEARTBEAT datagram
         of its own to every matched reader, for each reader it delivered to (a capture of
         100 robots: 4.3 heartbeats per sample per reader, each answered by an ACKNACK). That
         load overflowed the recorder's socket and the repairs kept it overflowing: 100
         robots ran at 650-750 robot-steps/s with 27 kB per robot-step on loopback, and at
         3500-4200 with 5.2-5.5 kB without it (bench/fleet_bench.sh). The periodic heartbeat
         below still drives every repair. -->
    <data_writer profile_name="lockstep_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>100000000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>100000</max_samples_per_instance>
          <allocated_samples>4096</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><nanosec>20000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="lockstep_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>100000000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>100000</max_samples_per_instance>
          <allocated_samples>4096</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- lockstep batches (nadc/RobotStateBatch, ReferenceBatch, WheelTorqueBatch,
         EstimatorDiagnosticsBatch: services/common/include/nadc/dds/batching.hpp): the
         lockstep QoS above for a topic without a key (one instance per writer), a history as
         deep in samples as a robot's, and payloads allocated at each sample's own size and
         reused (DYNAMIC_REUSABLE): the default PREALLOCATED gives every sample of the history
         the type's maximum size, 256 states = 48 kB, 64 diagnostics = 66 kB. -->
    <data_writer profile_name="lockstep_batch_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>100000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>100000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><nanosec>20000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="lockstep_batch_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>100000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>100000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- realtime control topics (RobotState, WheelTorque): newest value wins; 200 ms
         without a sample is a missed deadline; a writer whose process has not asserted it
         for 1 s (killed, stopped) is not alive. MANUAL_BY_TOPIC, asserted by
         nadc::dds::Participant every announcement_period: Fast DDS 2.9.1's AUTOMATIC
         liveliness is kept alive by any other live participant (participant.hpp). -->
    <data_writer profile_name="realtime_control_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <!-- fast repair: with the 3 s default heartbeat one lost packet on a lossy link holds
           back every later sample of a reliable writer for seconds -->
      <times>
        <heartbeatPeriod><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="realtime_control_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- WheelTorque, realtime: as the control profiles, with EXCLUSIVE ownership. Each
         robot's commands come from one controller only, the alive writer with the highest
         ownership strength (a primary 100, a standby 50, or any N: nadc-controller's standby
         and ownership-strength options); readers drop every other writer's samples. Fast DDS
         2.9.1 passes ownership on when the owner misses the reader's DEADLINE (200 ms: a
         killed, stopped or cut-off controller) or leaves (its participant's lease, 10 s), NOT
         when its liveliness lapses (DataReaderHistory::writer_not_alive runs on unmatch
         only): every reader of this topic must ask for the deadline, or a dead owner holds
         the robot for 10 s. Equal strengths: the lower writer GUID wins. Ownership is
         request/offered: a SHARED reader or writer matches none of these.
         Lockstep keeps SHARED ownership (lockstep_writer/_reader): a sample that ownership
         rejects is lost for good (reliable, acknowledged), and the lockstep plant, which
         waits for the command of each step, would wait forever on a controller restarted
         with the strength of a dead one that still owns the robot. Lockstep has no real time
         to keep, so no standby either: the controller refuses one there. -->
    <data_writer profile_name="realtime_torque_writer">
      <qos>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>100</value></ownershipStrength>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <!-- fast repair: with the 3 s default heartbeat one lost packet on a lossy link holds
           back every later sample of a reliable writer for seconds -->
      <times>
        <heartbeatPeriod><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="realtime_torque_reader">
      <qos>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- realtime, everything else (references, diagnostics, health, commands) -->
    <data_writer profile_name="realtime_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>200000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>200</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <!-- fast repair: with the 3 s default heartbeat one lost packet on a lossy link holds
           back every later sample of a reliable writer for seconds -->
      <times>
        <heartbeatPeriod><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="realtime_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>200000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>200</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- observers of realtime WheelTorque (nadc echo, record; a second, SHARED reader
         realtime_reader sees lockstep's): EXCLUSIVE with the deadline that passes ownership on,
         KEEP_LAST 200 -->
    <data_reader profile_name="torque_observer_reader">
      <qos>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>200000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>200</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- realtime observers that keep no robot running (the monitor, nadc up's recorder): BEST_EFFORT, so
         a sample lost at their socket is a gap in their record, not a repair. Reliable, the
         recorder of 200 robots fell behind on a busy machine (1.4 million datagrams dropped
         at its full socket in 40 s), every writer's repairs to it cost the control loop its
         CPU, and 97 % of the intervals went stale (bench/fleet_realtime_bench.sh). -->
    <data_reader profile_name="realtime_observer_reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>200000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>200</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
    </data_reader>
    <!-- the same for realtime RobotState and WheelTorque, with the deadline and liveliness of
         the control readers (the monitor judges the services by them); WheelTorque EXCLUSIVE,
         with the deadline that passes ownership on -->
    <data_reader profile_name="realtime_control_observer_reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
    </data_reader>
    <data_reader profile_name="realtime_torque_observer_reader">
      <qos>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>200000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>200</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
    </data_reader>

    <!-- realtime references: as realtime_writer, but a reader that matches late still gets
         the last few. The planner publishes Reference k+2 on state k; the plant repeats state
         0 until it is answered, so a controller whose side of the match with the planner
         completed after references 0..2 were written never had a reference to answer with
         and the loop never closed (seen in CI under load: plant at k = 0, planner silent). -->
    <data_writer profile_name="realtime_reference_writer">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>8000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="realtime_reference_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>200000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>200</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- commands (Disturbance, PlanRequest): reliable, late readers get the last ones -->
    <data_writer profile_name="command_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="command_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
