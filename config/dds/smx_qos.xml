<?xml version="1.0" encoding="UTF-8" ?>
<!--
  smx's DDS QoS profiles, loaded by every smx process ($SMX_QOS_FILE overrides this file).
  Transport: shared memory with 64 MB segments, so that a VGA labeled cloud (~5.8 MB) goes
  between processes on one machine in one piece, plus UDPv4 for other machines.
  Data sharing is AUTOMATIC: used wherever a type allows it (bounded, plain types).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>smx_shm</transport_id>
        <type>SHM</type>
        <segment_size>67108864</segment_size>
        <maxMessageSize>67108864</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>smx_udp</transport_id>
        <type>UDPv4</type>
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
  </profiles>
</dds>
