"""How a run's processes find each other: the ROS discovery environment of a plan, and the Fast DDS profile of
runs over several hosts (``profiles/fastdds_hosts.xml``, whose comments say what it changes and why). No rclpy here.
"""

from __future__ import annotations

import os
from pathlib import Path

from ...plan.model import RunPlan

#: the Fast DDS profile of runs over several hosts (its comments say what it changes and why)
HOSTS_PROFILE = Path(__file__).resolve().parent / "profiles" / "fastdds_hosts.xml"
PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")


def discovery_environment(plan: RunPlan) -> dict[str, str]:
    """The environment variables that give a process the plan's ROS discovery (and, for a plan beyond one
    host, the Fast DDS profile of :data:`HOSTS_PROFILE`, unless the user named a profile of their own)."""
    if plan.ros.discovery == "localhost" and len(plan.hosts) == 1:
        return {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    env = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST" if plan.ros.discovery == "localhost" else "SUBNET"}
    if plan.ros.discovery == "peers":
        env["ROS_STATIC_PEERS"] = ";".join(plan.ros.peers)
    if not any(os.environ.get(v) for v in PROFILE_VARIABLES):
        env.update({v: str(HOSTS_PROFILE) for v in PROFILE_VARIABLES})
    return env
