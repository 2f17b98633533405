<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of qsdc_ros runs on one host (the launcher and every node
  process point FASTRTPS_DEFAULT_PROFILES_FILE here, with
  ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT, unless the user named a profile
  of their own). What it changes, and why:

  * UDPv4 on 127.0.0.1 only, no shared memory. ROS's LOCALHOST range always adds
    Fast DDS's shared-memory transport, and Fast DDS 2.14 loses a process killed
    with SIGKILL and started again: the new process gets the dead one's
    participant id and so its shared-memory port, finds it a zombie and makes it
    anew, while the writers of the other processes go on writing into the old
    one (eProsima/Fast-DDS#5053, #5469). The restarted DERs matched every topic
    and announced ready, and never received a measurement (measured: 1 rejoin in
    6-11 failed so; with this profile, none in the loops of docs/ros.md). Killed
    processes also left their segments in /dev/shm.
  * Discovery by unicast to the participants of 127.0.0.1 (initial peers, probing
    the first 32 participant ids of the domain), no multicast: nothing leaves the
    loopback interface. Participants of ROS's LOCALHOST range (a `ros2` command,
    a test's watcher) and of the default SUBNET range find these and are found.
  * receiveBufferSize 4 MiB on UDP (default: the system's, 212992 bytes here), as
    fastdds_hosts.xml. A participant receives the data of all its readers through
    one socket, and a loaded recorder lets it fill: with the default, the
    eavesdropper of mv-oberrhein (153 DERs, 418 links, 3 DER processes) had
    170815 datagrams dropped in a 200-step run, reliable QoS could not resend
    them as fast as she kept dropping, and the DERs left without her
    acknowledgements: 53-187 of her links lacked 7-196 of their 200 packets in
    every run. With 4 MiB: no drop, every packet recorded (docs/ros.md). The
    kernel caps it at net.core.rmem_max (4 MiB here; the launcher warns when it
    is lower).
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
        <transport_id>qsdc_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="qsdc_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>qsdc_loopback</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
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
    </data_writer>
    <data_reader profile_name="qsdc_reader" is_default_profile="true">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
