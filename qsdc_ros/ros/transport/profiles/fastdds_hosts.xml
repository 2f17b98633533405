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
  * sendBufferSize / receiveBufferSize 4 MiB on UDP (default: the system's,
    212992 bytes here). Fast DDS sends to every host through one UDP socket, and
    while the kernel resolves the MAC address of a host that is cut off, the
    datagrams for it wait in the neighbour queue (up to 212992 bytes by default,
    net.ipv4.neigh.*.unres_qlen_bytes) and count against that socket's send
    buffer: with the default buffer the socket was full, every send to every other
    host blocked until the address resolution failed (3 s), and the lockstep of
    the hosts still connected went at one step per 3 s (measured: stalls of 2-4.3 s
    in 8 of 23 partitions of 30-45 s; none with 4 MiB; README). The larger receive
    buffer ended the drops of datagrams arriving in bursts (UDP RcvbufErrors: a few
    hundred per run on the plant's host before, none after; reliable QoS resent
    them, so trajectories were right either way). The kernel caps both at
    net.core.wmem_max / rmem_max (4 MiB here): raise those on
    hosts where they are lower.
  * Transports: UDPv4 with the wider peer range only, between the processes of one
    host too: no shared memory, which loses a process killed with SIGKILL and
    started again (fastdds_localhost.xml says how).
  * Memory (with RMW_FASTRTPS_USE_QOS_FROM_XML=1, which the launcher and every
    node process set with this profile: rmw_fastrtps otherwise overrides these
    three settings with its own): the history of every writer and reader is
    DYNAMIC, Fast DDS's DYNAMIC_RESERVE: a sample's memory is allocated when it
    enters the history and freed when it leaves. rmw_fastrtps's own choice,
    PREALLOCATED_WITH_REALLOC, keeps every pool at the largest size it ever grew
    to: a lockstep writer keeps up to 1000 samples (its depth) for a reader that
    stopped acknowledging (a killed process, until its lease expires; a host cut
    off), and each fault that filled a history added to the process's memory for
    good (measured in a chaos run: the plant +5.5 MB after its warm-up; 12
    writers whose reader was killed: +28 MB, kept). Freed, that memory goes back
    to malloc, and every node process gives what malloc holds free back to the
    system every few seconds (qsdc_ros.ros.nodes.runtime.start_releasing_memory).
    The rest is what rmw_fastrtps sets when it is left to choose: synchronous
    publishing, no data sharing, PREALLOCATED_WITH_REALLOC for discovery (its
    messages outgrow 5000 bytes).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>qsdc_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="qsdc_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>qsdc_udp</transport_id>
        </userTransports>
        <builtin>
          <readerHistoryMemoryPolicy>PREALLOCATED_WITH_REALLOC</readerHistoryMemoryPolicy>
          <writerHistoryMemoryPolicy>PREALLOCATED_WITH_REALLOC</writerHistoryMemoryPolicy>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="qsdc_writer" is_default_profile="true">
      <qos>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>20000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="qsdc_reader" is_default_profile="true">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
