<?xml version="1.0" encoding="UTF-8" ?>
<!--
  nadc Fast DDS profile for the docker compose network (deploy/docker-compose.yml).
  Every container has its own network stack and its own /dev/shm, so:
  - builtin transports off; one user transport: UDPv4 on every interface of the container
    (the compose bridge, plus its loopback); no shared-memory transport, data sharing off
  - default discovery: SPDP multicast (239.255.0.1) on the compose bridge, which carries
    multicast between the containers of one network; no initial peers to configure
  - the same participant profile name ("nadc_participant") and the same QoS profile names
    and QoS as localhost.xml, so every service runs unchanged when given this file as its
    profile file (the compose test checks that the two files name the same profiles).
  Not for a host with other networks attached: UDP and multicast go out on every interface
  the container has. Use localhost.xml for runs on one machine without containers.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>nadc_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="nadc_participant">
      <rtps>
        <name>nadc</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>nadc_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- lockstep: nothing may be lost or overwritten (the plant waits for WheelTorque k) -->
    <data_writer profile_name="lockstep_writer">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
      <times>
        <heartbeatPeriod><nanosec>20000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="lockstep_reader">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- realtime control topics (RobotState, WheelTorque): newest value wins; a period
         without a sample is a missed deadline; a writer silent for 1 s is not alive -->
    <data_writer profile_name="realtime_control_writer">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="realtime_control_reader">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_reader>

    <!-- realtime, everything else (references, diagnostics, health, commands) -->
    <data_writer profile_name="realtime_writer">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="realtime_reader">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_reader>

    <!-- commands (Disturbance, PlanRequest): reliable, late readers get the last ones -->
    <data_writer profile_name="command_writer">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="command_reader">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    </data_reader>
  </profiles>
</dds>
