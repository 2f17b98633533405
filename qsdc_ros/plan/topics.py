"""The topic catalogue of a qsdc_ros network: every kind of topic, once. No ROS here.

Each :class:`TopicEntry` gives a topic's name pattern, message type, QoS profile
(by name: ``qsdc_ros/ros/transport/qos.py`` holds the profiles), its writer and
reader rules, when a run has it, and what it carries. From it come the run
plan's topics with their writers and readers (:func:`qsdc_ros.plan.build_plan`),
through the plan the type and QoS of every node's publishers and subscriptions,
and the topic table of docs/ros.md (:func:`markdown_table`; a test checks that
the page holds it and prints the table when it does not).

A rule is a tuple of the words of :data:`MEMBERS`, each standing for the nodes
of a run it names for one topic; a condition is a key of :data:`CONDITIONS`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

#: the QoS profiles a topic's writers may offer (recorders read keep-all whatever the topic's profile)
QOS_NAMES = ("lockstep", "latched")


@dataclass(frozen=True)
class TopicEntry:
    """One kind of topic of the catalogue.

    Attributes
    ----------
    key : str
        Its name in the catalogue (:data:`CATALOGUE`).
    kind : str
        What the nodes that use it call it (a plan topic's ``kind``; several entries may share one).
    pattern : str
        The topic name, with ``{i}`` (the topic's DER, or a link's source) and ``{j}`` (a link's destination).
    type : str
        The message type, ``pkg/msg/Type``.
    qos : str
        The QoS profile its writers offer, one of :data:`QOS_NAMES`.
    writers, readers : tuple of str
        Who writes and who reads it: words of :data:`MEMBERS`.
    when : str
        The condition under which a run has it: a key of :data:`CONDITIONS`.
    carries : str
        What its messages hold, for the documentation.
    """

    key: str
    kind: str
    pattern: str
    type: str
    qos: str
    writers: tuple[str, ...]
    readers: tuple[str, ...]
    when: str = "always"
    carries: str = ""

    @property
    def scope(self) -> str:
        """``link`` (one topic per directed link), ``der`` (one per DER) or ``run`` (one per run)."""
        return "link" if "{j}" in self.pattern else "der" if "{i}" in self.pattern else "run"

    def name(self, i: int | None = None, j: int | None = None) -> str:
        """The topic's name for DER (or link source) ``i`` and link destination ``j``."""
        return self.pattern.format(i=i, j=j)


STRING = "std_msgs/msg/String"
CHANNEL_PACKET = "qsdc_msgs/msg/ChannelPacket"
QUBIT_BATCH, KEY_EXCHANGE_MESSAGE = "qsdc_msgs/msg/QubitBatch", "qsdc_msgs/msg/KeyExchangeMessage"

#: every kind of topic, in blocks of one scope each, in the order a plan lists them; a block is laid out instance by
#: instance (der1's measurement and command, then der2's, ...)
BLOCKS = ((
    TopicEntry("measurement", "measurement", "/qsdc/der{i}/measurement", "qsdc_msgs/msg/Measurement", "lockstep",
               ("plant",), ("der", "recorder"), carries="the plant's measurement of DER i for the step"),
    TopicEntry("command", "command", "/qsdc/der{i}/command", "qsdc_msgs/msg/Command", "lockstep",
               ("der",), ("plant", "recorder"),
               carries="u_i and φ_i, with the DER's telemetry of the step: pinner, Bloch vector, rejected-packet "
                       "count"),
), (
    TopicEntry("clock", "clock", "/clock", "rosgraph_msgs/msg/Clock", "lockstep", ("plant",), ("recorder", "kme"),
               carries="the step's simulated time (for `use_sim_time` users too)"),
    TopicEntry("state", "state", "/qsdc/plant/state", "qsdc_msgs/msg/PlantState", "lockstep", ("plant",),
               ("recorder",), carries="one trajectory row"),
    TopicEntry("ready", "ready", "/qsdc/ready", STRING, "latched", ("others",), ("plant",),
               carries="`<node>@<run id>` once the node's topics are matched"),
    # the first node of every other process hears the run's end, and its process tells its host's launcher:
    # readiness then proves every host can hear it (the plant's publisher must have matched them all) and the
    # plant waits for their acknowledgements on its way out
    TopicEntry("run_end", "run_end", "/qsdc/run_end", STRING, "latched", ("plant",), ("process_heads",),
               carries="JSON: run id, status, detail, nodes lost"),
    TopicEntry("diagnostics", "diagnostics", "/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", "lockstep",
               ("all",), ("recorder", "eavesdropper"),
               carries="one status a second (each writer's final one lists the steps it published on each of "
                       "its topics, `published_steps:<topic>`: the recorders check their bags against them)"),
    TopicEntry("plug", "plug", "/qsdc/plug", STRING, "lockstep", ("ders",), ("plant", "recorder"), "pluggable",
               carries="JSON: a DER leaving the grid (deactivated) or rejoining it (activated): der, plugged, "
                       "after_step"),
    TopicEntry("alarm", "alarm", "/qsdc/alarms", STRING, "lockstep", ("ders",), ("plant", "recorder"), "keyed",
               carries="JSON: a DER's eavesdropping alarm (link, t, receiver, checks, failures)"),
), (
    TopicEntry("channel", "link", "/qsdc/channel/der{i}_to_der{j}", CHANNEL_PACKET, "lockstep",
               ("source", "forger"), ("receiver", "eavesdropper", "forger"), "quantum_links",
               carries="source, destination, step, stamp, two `DensityMatrix` twins, `auth_tag`"),
    TopicEntry("classical", "link", "/qsdc/classical/der{i}_to_der{j}", "qsdc_msgs/msg/ClassicalPacket", "lockstep",
               ("source",), ("receiver", "eavesdropper"), "classical_links", carries="Ω_i in the clear"),
    TopicEntry("intercepted", "link", "/qsdc/intercepted/der{i}_to_der{j}", CHANNEL_PACKET, "lockstep",
               ("eavesdropper",), ("destination",), "intercept_resend",
               carries="what the eavesdropper resends in place of the packet she took"),
), (
    TopicEntry("bb84_qubits", "bb84_qubits", "/qsdc/bb84/qubits/der{i}_to_der{j}", QUBIT_BATCH, "lockstep",
               ("source",), ("receiver", "eavesdropper", "recorder"), "bb84",
               carries="link, first index, count, the qubits' density matrices as flat real and imaginary parts"),
    TopicEntry("bb84_intercepted", "bb84_qubits", "/qsdc/intercepted/bb84/der{i}_to_der{j}", QUBIT_BATCH,
               "lockstep", ("eavesdropper",), ("destination", "recorder"), "bb84_intercept_resend",
               carries="the qubits as the eavesdropper resends them"),
    TopicEntry("bb84_classical", "bb84_classical", "/qsdc/bb84/classical/der{i}_to_der{j}", KEY_EXCHANGE_MESSAGE,
               "lockstep", ("source",), ("destination", "eavesdropper", "recorder"), "bb84",
               carries="link, sender, seq, kind, JSON payload, HMAC tag: every message DER i sends DER j, for both "
                       "exchanges between them"),
), (
    TopicEntry("kme_keys", "kme_keys", "/qsdc/kme/keys/der{i}_to_der{j}", STRING, "latched", ("source",),
               ("destination", "recorder"), "etsi014",
               carries="JSON: the key_IDs of each batch of keys DER i took from its KME for the link (seq, "
                       "key_IDs), then the first step that may use it (seq, first_step); no key material"),
    TopicEntry("kme_acks", "kme_acks", "/qsdc/kme/acks/der{i}_to_der{j}", STRING, "latched", ("destination",),
               ("source", "recorder"), "etsi014",
               carries="JSON: DER j holds batch seq of the link's keys (fetched from its KME by their IDs) and "
                       "proposes the first step that may use it"),
), (
    TopicEntry("bb84_results", "bb84_result", "/qsdc/bb84/results", STRING, "lockstep", ("ders",),
               ("plant", "recorder"), "bb84",
               carries="JSON: each end's QBER, bit counts, status and reason per link; no key material"),
))
ENTRIES = tuple(entry for block in BLOCKS for entry in block)
CATALOGUE = {entry.key: entry for entry in ENTRIES}
#: what a topic carries, for the nodes that use it
TOPIC_KINDS = tuple(dict.fromkeys(entry.kind for entry in ENTRIES))
#: every message type a plan's topics may carry
MESSAGE_TYPES = tuple(dict.fromkeys(entry.type for entry in ENTRIES))
#: the message types a topic of each kind may carry
TYPES_OF_KIND = {kind: tuple(dict.fromkeys(e.type for e in ENTRIES if e.kind == kind)) for kind in TOPIC_KINDS}


@dataclass(frozen=True)
class RunShape:
    """What of a run decides its topics and their endpoints.

    Attributes
    ----------
    ders : dict of int to str
        DER id -> node name, in id order.
    nodes : tuple of str
        Every node of the run, in plan order.
    process_heads : tuple of str
        The first node of every process that does not host the plant.
    links : tuple of (int, int)
        The directed links of the communication graph, in order.
    tapped : frozenset of (int, int)
        The links the eavesdropper taps.
    attacked : (int, int) or None
        The link the forger attacks.
    link_kind : {"quantum", "classical", None}
        What the controller's links carry (None: it has none).
    keyed : bool
        The controller checks its links (eavesdropping alarms).
    bb84 : bool
        The link keys come from BB84 exchanges before the run.
    intercept_resend : bool
        The eavesdropper intercepts and resends on every link.
    pluggable : bool
        The DERs' lifecycle can unplug them from the grid (lifecycle services, a microgrid plant).
    etsi014 : bool
        The link keys come from a key manager over ETSI GS QKD 014 (``key_source = etsi014``).
    """

    ders: dict
    nodes: tuple[str, ...]
    process_heads: tuple[str, ...]
    links: tuple = ()
    tapped: frozenset = frozenset()
    attacked: tuple | None = None
    link_kind: str | None = None
    keyed: bool = False
    bb84: bool = False
    intercept_resend: bool = False
    pluggable: bool = False
    etsi014: bool = False

    def has(self, role: str) -> bool:
        return role in self.nodes


#: the words of the writer and reader rules: (the nodes of a run it stands for at DER or link i, j; its phrase in the
#: docs). On a link topic ``eavesdropper`` and ``forger`` stand for her / it only where she taps / it attacks the link.
MEMBERS: dict[str, tuple[Callable[[RunShape, int | None, int | None], tuple[str, ...]], str]] = {
    "plant": (lambda s, i, j: ("plant",), "plant"),
    "recorder": (lambda s, i, j: ("recorder",) if s.has("recorder") else (), "recorder"),
    "kme": (lambda s, i, j: ("kme",) if s.has("kme") else (), "the run's own KME (`key_source = etsi014`)"),
    "eavesdropper": (lambda s, i, j: ("eavesdropper",) if s.has("eavesdropper") and (j is None or (i, j) in s.tapped)
                     else (), "eavesdropper"),
    "forger": (lambda s, i, j: ("forger",) if s.attacked == (i, j) else (), "forger (`--attack`)"),
    "der": (lambda s, i, j: (s.ders[i],), "DER i"),
    "source": (lambda s, i, j: (s.ders[i],), "DER i"),
    "destination": (lambda s, i, j: (s.ders[j],), "DER j"),
    "receiver": (lambda s, i, j: () if s.intercept_resend else (s.ders[j],), "DER j (not with --intercept-resend)"),
    "ders": (lambda s, i, j: tuple(s.ders.values()), "every DER"),
    "others": (lambda s, i, j: tuple(n for n in s.nodes if n != "plant"), "every node but the plant"),
    "all": (lambda s, i, j: s.nodes, "every node"),
    "process_heads": (lambda s, i, j: s.process_heads, "the first node of every other process (so every host)"),
}

#: when a run has a topic: (the test on its shape, its phrase in the docs)
CONDITIONS: dict[str, tuple[Callable[[RunShape], bool], str]] = {
    "always": (lambda s: True, "every run"),
    "keyed": (lambda s: s.keyed, "`qsdc-keyed` (check pairs)"),
    "quantum_links": (lambda s: s.link_kind == "quantum", "QSDC, QDC"),
    "classical_links": (lambda s: s.link_kind == "classical", "DAPI"),
    "intercept_resend": (lambda s: s.intercept_resend, "`--intercept-resend`"),
    "bb84": (lambda s: s.bb84, "`link_keys = bb84`, before step 0"),
    "bb84_intercept_resend": (lambda s: s.bb84 and s.intercept_resend, "`link_keys = bb84` with `--intercept-resend`"),
    "etsi014": (lambda s: s.etsi014, "`key_source = etsi014`"),
    "pluggable": (lambda s: s.pluggable, "AC and DC scenarios with lifecycle services (not `--no-lifecycle`)"),
}


def members(rule: tuple[str, ...], shape: RunShape, i: int | None = None, j: int | None = None) -> tuple[str, ...]:
    """The nodes of ``shape`` a writer or reader ``rule`` names for DER (or link source) ``i`` and destination ``j``,
    each once, in the rule's order."""
    return tuple(dict.fromkeys(n for word in rule for n in MEMBERS[word][0](shape, i, j)))


def instances(shape: RunShape) -> list[tuple[TopicEntry, int | None, int | None]]:
    """(entry, i, j) of every topic a run of ``shape`` has, in plan order (see :data:`BLOCKS`)."""
    where = {"run": [(None, None)], "der": [(i, None) for i in shape.ders], "link": list(shape.links)}
    out = []
    for block in BLOCKS:
        present = [e for e in block if CONDITIONS[e.when][0](shape)]
        out += [(entry, i, j) for i, j in where[block[0].scope] for entry in present]
    return out


READY, RUN_END, CLOCK = CATALOGUE["ready"].pattern, CATALOGUE["run_end"].pattern, CATALOGUE["clock"].pattern
PLANT_STATE, DIAGNOSTICS = CATALOGUE["state"].pattern, CATALOGUE["diagnostics"].pattern
ALARMS, BB84_RESULTS, PLUG = CATALOGUE["alarm"].pattern, CATALOGUE["bb84_results"].pattern, CATALOGUE["plug"].pattern
#: the first part of the names of the channel links (``/qsdc/channel/der<i>_to_der<j>``)
CHANNEL_PREFIX = CATALOGUE["channel"].pattern.split("/der")[0]


def measurement_topic(der_id: int) -> str:
    """Plant -> DER ``der_id`` (qsdc_msgs/Measurement)."""
    return CATALOGUE["measurement"].name(der_id)


def command_topic(der_id: int) -> str:
    """DER ``der_id`` -> plant and recorder (qsdc_msgs/Command, with the DER's telemetry of the step)."""
    return CATALOGUE["command"].name(der_id)


def channel_topic(source: int, destination: int) -> str:
    """The quantum-channel link from DER ``source`` to DER ``destination`` (qsdc_msgs/ChannelPacket)."""
    return CATALOGUE["channel"].name(source, destination)


def bb84_qubits_topic(source: int, destination: int, intercepted: bool = False) -> str:
    """The BB84 qubits of link ``source`` > ``destination`` (qsdc_msgs/QubitBatch); ``intercepted``: the topic an
    intercept-resend eavesdropper forwards them on."""
    return CATALOGUE["bb84_intercepted" if intercepted else "bb84_qubits"].name(source, destination)


def bb84_classical_topic(source: int, destination: int) -> str:
    """Every BB84 classical message DER ``source`` sends DER ``destination`` (qsdc_msgs/KeyExchangeMessage): as the
    sender of link source>destination and as the receiver of link destination>source."""
    return CATALOGUE["bb84_classical"].name(source, destination)


def _phrase(entry: TopicEntry, rule: tuple[str, ...], reading: bool) -> str:
    tapping = reading and entry.scope == "link"  # she reads only the links she taps (all, unless --links)
    return ", ".join(MEMBERS[word][1] + (" (on the links she taps)" if tapping and word == "eavesdropper" else "")
                     for word in rule)


def markdown_table() -> str:
    """The topic table of docs/ros.md: one row per catalogue entry."""
    rows = ["| topic | type | QoS | from → to | when | carries |", "|---|---|---|---|---|---|"]
    for e in ENTRIES:
        name = e.pattern.replace("{i}", "<i>").replace("{j}", "<j>")
        rows.append(f"| `{name}` | `{e.type.replace('/msg/', '/')}` | {e.qos} | {_phrase(e, e.writers, False)} → "
                    f"{_phrase(e, e.readers, True)} | {CONDITIONS[e.when][1]} | {e.carries} |")
    return "\n".join(rows) + "\n"
