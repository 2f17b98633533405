<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of qsdc_ros runs spread over several hosts (the launcher and
  `qsdc host` point FASTRTPS_DEFAULT_PROFILES_FILE here for plans with more than
  one host or a discovery other than localhost). What it changes, and why:

  * heartbeatPeriod 20 ms (default 3 s): a reliable writer resends a lost sample
    only after a reader NACKs it, and a reader NACKs only on a heartbeat. With the
    default, one lost datagram stalls a lockstep step for up to 3 s, long enough
    for the plant to count a DER as disconnected (measured: 5 ms + 1 % loss gave a
    ping-pong p99 of 2.6 s and a wrong run; with 20 ms, p99 48 ms and bit-identical).
  * maxInitialPeersRange 32 (default 4): with static peers (ROS_STATIC_PEERS, for
    networks without multicast) Fast DDS probes only the first N participants of
    each peer host; a host running more than four ROS processes was never found.
  * non_blocking_send on UDP (default off): a blocking send_to can stall the
    sending thread, and with it the node, while a peer host is unreachable
    (eProsima/Fast-DDS#4848); a datagram the socket cannot take now counts as
    lost, and reliable QoS resends it.
  * Transports: shared memory (between the processes of one host) and UDPv4 with
    the wider peer range; shared memory never crosses hosts or network namespaces.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>qsdc_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>qsdc_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <non_blocking_send>true</non_blocking_send>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="qsdc_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>qsdc_shm</transport_id>
          <transport_id>qsdc_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
    <data_writer profile_name="qsdc_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>20000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
