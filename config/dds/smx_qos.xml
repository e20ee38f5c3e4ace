<?xml version="1.0" encoding="UTF-8" ?>
<!--
  smx's DDS QoS profiles, loaded by every smx process ($SMX_QOS_FILE overrides this file).
  Transport: shared memory with 14 MB segments, so that two VGA labeled clouds (~5.8 MB each)
  can be in flight between processes on one machine, each in one piece, plus UDPv4 for other
  machines. Fast DDS zero-fills a participant's whole segment when it creates it, so the segment
  counts fully in every host's resident memory and start-up time: 64 MB segments cost 68 MB of
  RSS and ~270 ms per host for no gain in latency (tools/bench/README.md).
  Data sharing is AUTOMATIC: used wherever a type allows it (bounded, plain types).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>smx_shm</transport_id>
        <type>SHM</type>
        <segment_size>14680064</segment_size>
        <maxMessageSize>14680064</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>smx_udp</transport_id>
        <type>UDPv4</type>
        <!-- 4 MB socket buffers, not the kernel's 208 KB default: a VGA cloud (4.6 MB, ~72 UDP
             datagrams) arrives as one burst, which overflowed a 208 KB receive buffer, so every
             repair of it was mostly dropped again. Across two namespaces with 5 ms delay and 1 %
             loss the main scenario moved 27 GB in 33 s (one cloud waited 30 s) with the default,
             137 MB in 1.5 s with these (tools/crosshost_loop.sh, issue 26). The kernel caps them at
             net.core.rmem_max / wmem_max (README: raise those on hosts where they are lower).
             smx_bench_crosshost (a 640x480 LabeledPointCloud, 5.8 MB, at 5 Hz between two namespaces
             over veth, smx ports, one run comparing both files, load average 2 to 18 from other work):
             one-way median 28.1 ms (p90 49.6) with the default, 17.2 ms (p90 20.9) with 4 MB; under
             smx_cpu_hog 97 of 100 clouds lost with the default, 0 lost (49.3 ms) with 4 MB
             (tools/bench/README.md). Kept synchronous publishing, Fast DDS's 65500 B messages and
             the 100 ms heartbeat: asynchronous publishing, a flow controller, smaller messages and a
             20 ms heartbeat measured no gain there. -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="smx_participant" is_default_profile="true">
      <rtps>
        <name>smx</name>
        <userTransports>
          <transport_id>smx_shm</transport_id>
          <transport_id>smx_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- Hosts start together on a busy machine: announce for 2 s, not 0.5 s, so that no
                 pair waits for the next periodic announcement (3 s) to find each other. -->
            <!-- Every 0.5 s, not Fast DDS's 3 s: a reply to a newcomer's announcement that got lost
                 (seen with the SHM transport on a loaded machine) is made up for within 0.5 s, so
                 that one-shot tools (smx monitor with once, smx swap) find every host quickly. -->
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>20</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Component ports. -->
    <data_writer profile_name="smx_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <times>
        <!-- Fast DDS's 3 s default lets a KEEP_LAST history overwrite a lost sample before it is
             repaired; with 100 ms the writer asks for acknowledgements well within its history. -->
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="smx_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Inputs of sensor streams that a consumer may take slower than they come (scenario
         `qos: {cloud: smx_reader_sensor}`, like ROS 2's sensor-data QoS): only the 4 newest samples
         wait, older ones are dropped (and counted from header sequence numbers), so memory stays
         at 4 samples: 18 MB of VGA clouds instead of the 147 MB of smx_reader's 32. -->
    <data_reader profile_name="smx_reader_sensor">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>4</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Outputs of small messages whose readers must not lose any (.qos("smx_writer_deep")): a
         reliable writer keeps 1000 samples for repair, so a reader that acknowledges late still gets all. -->
    <data_writer profile_name="smx_writer_deep">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1000</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <!-- Inputs of small messages that must not lose any while their component is busy or still
         connecting (ports declared with .qos("smx_reader_deep")): 1000 samples of history. -->
    <data_reader profile_name="smx_reader_deep">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1000</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- smx/monitor/status: keyed by component, the latest status of each kept for late joiners. -->
    <data_writer profile_name="smx_status_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <!-- Fast DDS's 3 s default lets a KEEP_LAST history overwrite a lost sample before it is
             repaired; with 100 ms the writer asks for acknowledgements well within its history. -->
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="smx_status_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- Ros2Bridge's ROS 2 side. Writers as a ROS 2 publisher with the default QoS profile (reliable,
         volatile, keep last 10): matched by ROS 2's default (reliable) and sensor-data (best-effort)
         subscriptions alike. Camera readers keep the 5 newest samples; reliable by default (they
         match ROS 2 publishers of the default profile and get lost fragments of large clouds
         repaired: best effort over UDP lost every VGA cloud of a Cyclone DDS writer here, whose
         burst overflows the socket buffer), best effort with the bridge's camera_reliable: false
         (to match a driver publishing with the sensor-data profile). -->
    <data_writer profile_name="smx_ros2_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="smx_ros2_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>5</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_reader profile_name="smx_ros2_reader_best_effort">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>5</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
