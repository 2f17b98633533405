"""How a run's processes find each other: the ROS discovery environment of a plan, and the Fast DDS profiles of
runs on one host (``profiles/fastdds_localhost.xml``) and over several hosts (``profiles/fastdds_hosts.xml``),
whose comments say what they change and why. No rclpy here.
"""

from __future__ import annotations

import os
from pathlib import Path

from ...plan.model import RunPlan

#: the Fast DDS profile of runs over several hosts (its comments say what it changes and why)
HOSTS_PROFILE = Path(__file__).resolve().parent / "profiles" / "fastdds_hosts.xml"
#: the Fast DDS profile of runs on this host only: UDP on the loopback interface, no shared memory
LOCALHOST_PROFILE = HOSTS_PROFILE.with_name("fastdds_localhost.xml")
PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")
#: with our profiles: rmw_fastrtps takes the history memory policy (and publish mode, data sharing, discovery's
#: memory policy) from the profile instead of setting its own (the profiles' comments say why)
QOS_FROM_XML = {"RMW_FASTRTPS_USE_QOS_FROM_XML": "1"}


def discovery_environment(plan: RunPlan) -> dict[str, str]:
    """The environment variables that give a process the plan's ROS discovery, with the Fast DDS profile of
    :data:`LOCALHOST_PROFILE` (a plan on this host only) or :data:`HOSTS_PROFILE` and :data:`QOS_FROM_XML`, unless
    the user named a profile of their own (then a plan on this host only gets ROS's LOCALHOST range, and
    rmw_fastrtps its own QoS settings)."""
    ours = (str(LOCALHOST_PROFILE), str(HOSTS_PROFILE))  # what a parent process of the run set
    own_profile = any(os.environ.get(v) not in (None, "", *ours) for v in PROFILE_VARIABLES)
    if plan.ros.discovery == "localhost" and len(plan.hosts) == 1:
        if own_profile:
            return {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
        # SYSTEM_DEFAULT: ROS's LOCALHOST range would add the shared-memory transport the profile leaves out
        return {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT",
                **{v: str(LOCALHOST_PROFILE) for v in PROFILE_VARIABLES}, **QOS_FROM_XML}
    env = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST" if plan.ros.discovery == "localhost" else "SUBNET"}
    if plan.ros.discovery == "peers":
        env["ROS_STATIC_PEERS"] = ";".join(plan.ros.peers)
    if not own_profile:
        env.update({**{v: str(HOSTS_PROFILE) for v in PROFILE_VARIABLES}, **QOS_FROM_XML})
    return env
