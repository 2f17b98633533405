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
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
