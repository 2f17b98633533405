"""QoS profiles of a qsdc_ros network, and their rosbag2 YAML form for MCAP metadata."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

#: lockstep traffic: nothing may be lost. A reliable writer drops a sample for good once ``depth`` newer ones
#: overwrote it before every reader acknowledged it, and on one host a reader that missed a sample (a full
#: shared-memory port) asks again only at the next heartbeat, 3 s by default, when at 100-200 steps/s a depth
#: of 100 may already be overwritten: the writers keep 1000 samples (5-10 s of steps).
LOCKSTEP = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)
#: what a DER reads its measurements with: only the newest one matters (the plant publishes step k + 1 once
#: every DER answered step k, or counted it as disconnected), so a DER whose process started while the lockstep
#: ran acts on the step in progress at once instead of working through the steps queued meanwhile
NEWEST = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)
#: what recorders subscribe with: a recorder that falls behind queues instead of overwriting (KEEP_LAST
#: would drop the oldest unread samples of a link once it lags by ``depth`` steps)
RECORDING = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)
#: readiness announcements: a late joiner still sees who is ready
LATCHED = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: what latched topics are read with: every sample kept until taken. A keyless KEEP_LAST reader keeps ``depth``
#: samples of all its writers together, and acknowledges a sample once it is in its history, taken or not: the
#: plant of a 150-DER ring (151 announcers) that took its announcements slower than they came (a loaded host)
#: lost the oldest for good and waited for "never ready" DERs that had announced long before.
LATCHED_ALL = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)


#: the profile a topic's writers offer, by its name in the run plan
PROFILES = {"lockstep": LOCKSTEP, "latched": LATCHED}
#: the profile a topic's readers ask for, by its name in the run plan
READER_PROFILES = {"lockstep": LOCKSTEP, "latched": LATCHED_ALL}


def qos_yaml(profile: QoSProfile) -> str:
    """``offered_qos_profiles`` metadata as rosbag2 (Jazzy) writes it: a YAML list of one profile."""
    history = "keep_last" if profile.history == HistoryPolicy.KEEP_LAST else "keep_all"
    reliability = "reliable" if profile.reliability == ReliabilityPolicy.RELIABLE else "best_effort"
    durability = "transient_local" if profile.durability == DurabilityPolicy.TRANSIENT_LOCAL else "volatile"
    inf = {"sec": 9223372036, "nsec": 854775807}
    lines = [
        f"- history: {history}",
        f"  depth: {profile.depth}",
        f"  reliability: {reliability}",
        f"  durability: {durability}",
    ]
    for key in ("deadline", "lifespan"):
        lines += [f"  {key}:", f"    sec: {inf['sec']}", f"    nsec: {inf['nsec']}"]
    lines += ["  liveliness: automatic", "  liveliness_lease_duration:", f"    sec: {inf['sec']}",
              f"    nsec: {inf['nsec']}", "  avoid_ros_namespace_conventions: false"]
    return "\n".join(lines) + "\n"
