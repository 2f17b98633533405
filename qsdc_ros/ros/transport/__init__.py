"""What travels between the nodes: message bytes and objects, message types, QoS, and how processes find each other.

``wire`` packs and unpacks the lockstep's messages as CDR bytes with ``struct``;
``codec`` and ``bb84_codec`` convert between the core's data and the
``qsdc_msgs`` message classes (validating everything that arrives on a link);
``message_types`` finds a type's class, definition and hash by name; ``qos``
holds the QoS profiles the plan's topics name; ``discovery`` the environment of a
plan's ROS discovery and ``profiles/fastdds_hosts.xml``, the Fast DDS profile of
runs over several hosts; ``udp_sockets`` what the kernel dropped on a process's
UDP sockets and the cap it puts on the profiles' receive buffers.
"""
