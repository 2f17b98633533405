"""Topic names of a qsdc_ros network (documented in the README)."""

from __future__ import annotations

READY = "/qsdc/ready"            # std_msgs/String: "der<id>", "eavesdropper", "recorder"
CLOCK = "/clock"                 # rosgraph_msgs/Clock: simulated time of the step
PLANT_STATE = "/qsdc/plant/state"  # qsdc_msgs/PlantState: one trajectory row per step


CHANNEL_PREFIX = "/qsdc/channel"
#: where an intercept-resend eavesdropper forwards the states she collapsed, and the receivers then listen
INTERCEPTED_PREFIX = "/qsdc/intercepted"


def channel_topic(source: int, destination: int, prefix: str = CHANNEL_PREFIX) -> str:
    """The quantum-channel link from DER ``source`` to DER ``destination`` (qsdc_msgs/ChannelPacket)."""
    return f"{prefix}/der{source}_to_der{destination}"


def classical_topic(source: int, destination: int) -> str:
    """The classical DAPI link from DER ``source`` to DER ``destination`` (qsdc_msgs/ClassicalPacket)."""
    return f"/qsdc/classical/der{source}_to_der{destination}"


def measurement_topic(der_id: int) -> str:
    """Plant -> DER ``der_id`` (qsdc_msgs/Measurement)."""
    return f"/qsdc/der{der_id}/measurement"


def command_topic(der_id: int) -> str:
    """DER ``der_id`` -> plant (qsdc_msgs/Command)."""
    return f"/qsdc/der{der_id}/command"


def telemetry_topic(der_id: int) -> str:
    """DER ``der_id`` -> recorder (qsdc_msgs/Telemetry)."""
    return f"/qsdc/der{der_id}/telemetry"


def link_topics(edges, classical: bool) -> list[tuple[str, str]]:
    """(topic, type) of every directed link of a communication graph."""
    make, kind = (classical_topic, "qsdc_msgs/msg/ClassicalPacket") if classical else \
        (channel_topic, "qsdc_msgs/msg/ChannelPacket")
    out = []
    for i, j in edges:
        out += [(make(i, j), kind), (make(j, i), kind)]
    return sorted(out)


def run_topics(ids) -> list[tuple[str, str]]:
    """(topic, type) of everything but the links: what the run recorder keeps."""
    out = [(CLOCK, "rosgraph_msgs/msg/Clock"), (PLANT_STATE, "qsdc_msgs/msg/PlantState")]
    for i in ids:
        out += [(measurement_topic(i), "qsdc_msgs/msg/Measurement"), (command_topic(i), "qsdc_msgs/msg/Command"),
                (telemetry_topic(i), "qsdc_msgs/msg/Telemetry")]
    return out
