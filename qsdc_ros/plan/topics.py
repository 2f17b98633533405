"""Topic names and types of a qsdc_ros network (documented in the README). No ROS here."""

from __future__ import annotations

READY = "/qsdc/ready"            # std_msgs/String: "<node>@<run id>" once the node's topics are matched
ALARMS = "/qsdc/alarms"          # std_msgs/String: a DER's eavesdropping alarm as JSON (keyed controllers)
RUN_END = "/qsdc/run_end"        # std_msgs/String: "<run id> complete" or "<run id> failed: why" (every host stops)
CLOCK = "/clock"                 # rosgraph_msgs/Clock: simulated time of the step
PLANT_STATE = "/qsdc/plant/state"  # qsdc_msgs/PlantState: one trajectory row per step
DIAGNOSTICS = "/diagnostics"     # diagnostic_msgs/DiagnosticArray: each node's health, once a second

CHANNEL_PREFIX = "/qsdc/channel"
CLASSICAL_PREFIX = "/qsdc/classical"
#: where an intercept-resend eavesdropper forwards the states she collapsed, and the receivers then listen
INTERCEPTED_PREFIX = "/qsdc/intercepted"

#: BB84 link keys (``link_keys = bb84``): the exchange's qubits on each directed link, its classical messages
#: from one DER to another, and each DER's outcome of its exchanges (std_msgs/String, JSON) for the plant
BB84_QUBITS_PREFIX = "/qsdc/bb84/qubits"
BB84_CLASSICAL_PREFIX = "/qsdc/bb84/classical"
BB84_RESULTS = "/qsdc/bb84/results"
#: where an intercept-resend eavesdropper forwards the BB84 qubits she measured, and the receivers then listen
BB84_INTERCEPTED_PREFIX = "/qsdc/intercepted/bb84"
QUBIT_BATCH, KEY_EXCHANGE_MESSAGE = "qsdc_msgs/msg/QubitBatch", "qsdc_msgs/msg/KeyExchangeMessage"

#: message type of each link kind of the controller registry
LINK_TYPES = {"quantum": "qsdc_msgs/msg/ChannelPacket", "classical": "qsdc_msgs/msg/ClassicalPacket"}
LINK_PREFIXES = {"quantum": CHANNEL_PREFIX, "classical": CLASSICAL_PREFIX}


def channel_topic(source: int, destination: int, prefix: str = CHANNEL_PREFIX) -> str:
    """The quantum-channel link from DER ``source`` to DER ``destination`` (qsdc_msgs/ChannelPacket)."""
    return f"{prefix}/der{source}_to_der{destination}"


def classical_topic(source: int, destination: int) -> str:
    """The classical DAPI link from DER ``source`` to DER ``destination`` (qsdc_msgs/ClassicalPacket)."""
    return channel_topic(source, destination, CLASSICAL_PREFIX)


def link_topic(kind: str, source: int, destination: int) -> str:
    """The topic of link ``source`` > ``destination`` for a controller whose links are ``kind``."""
    return channel_topic(source, destination, LINK_PREFIXES[kind])


def measurement_topic(der_id: int) -> str:
    """Plant -> DER ``der_id`` (qsdc_msgs/Measurement)."""
    return f"/qsdc/der{der_id}/measurement"


def command_topic(der_id: int) -> str:
    """DER ``der_id`` -> plant and recorder (qsdc_msgs/Command, with the DER's telemetry of the step)."""
    return f"/qsdc/der{der_id}/command"


def bb84_qubits_topic(source: int, destination: int, intercepted: bool = False) -> str:
    """The BB84 qubits of link ``source`` > ``destination`` (qsdc_msgs/QubitBatch); ``intercepted``: the topic an
    intercept-resend eavesdropper forwards them on."""
    return channel_topic(source, destination, BB84_INTERCEPTED_PREFIX if intercepted else BB84_QUBITS_PREFIX)


def bb84_classical_topic(source: int, destination: int) -> str:
    """Every BB84 classical message DER ``source`` sends DER ``destination`` (qsdc_msgs/KeyExchangeMessage): as the
    sender of link source>destination and as the receiver of link destination>source."""
    return channel_topic(source, destination, BB84_CLASSICAL_PREFIX)
