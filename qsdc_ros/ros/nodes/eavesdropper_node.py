"""The eavesdropper: a recorder of the channel links she taps, who checks her bag and may intercept and resend.

She records the links (and, with BB84 link keys, the exchanges) the plan has
her tap, as the run recorder records (:mod:`.recorder_node`). She reads
``/diagnostics`` only to check her bag against what each writer says it
published (its final ``published_to_der<j>`` counts): the bag's ``qsdc_audit``
record says what it lacks. With ``intercept_resend`` in her plan entry she also
forwards a collapsed copy of each packet on the topic its receiver reads
instead, and, with BB84 link keys, each qubit of the attacked links' exchanges
measured in a random basis and resent as found
(:class:`~qsdc_ros.eve.intercept_resend.Bb84InterceptResend`, as ``qsdc keys
--intercept-resend``).
"""

from __future__ import annotations

import json
import struct

from qsdc_msgs.msg import ChannelPacket
from rclpy.serialization import deserialize_message

from ...plan.model import RunPlan
from ...security.der_exchange import ExchangeRejected
from ...eve.intercept_resend import ATTACKERS, Bb84InterceptResend
from ..transport import bb84_codec, codec
from .command import parse
from .diagnostics import published_key
from .hosting import host
from .recorder_node import RecorderNode

#: the step of a channel or classical packet in its CDR bytes (after the 4-byte header and the 8-byte stamp)
STEP = struct.Struct("<Q")
#: the kinds of topics she forwards with intercept-resend (the classical exchange messages she only reads: their
#: tags stop her changing them)
FORWARDED = ("link", "bb84_qubits")


def missing_packets(links, reported: dict, counts: dict) -> tuple[dict[str, int], list[str]]:
    """Check a recording of link topics against what their writers said they published.

    Parameters
    ----------
    links : list of TopicSpec
        The recorded link topics (each with its writer nodes and its link).
    reported : dict
        Writer node -> the values of its latest /diagnostics status (``final`` "true" on its last one).
    counts : dict
        Topic -> messages recorded.

    Returns
    -------
    missing : dict
        Topic -> messages published but not recorded (only topics that lack some).
    unverified : list of str
        Topics with a writer that sent no final status with its count (a killed process): not checked.
    """
    missing, unverified = {}, []
    for topic in links:
        key = published_key(topic.link.destination)
        finals = [reported.get(w, {}) for w in topic.writers]
        if not all(f.get("final") == "true" and key in f for f in finals):
            unverified.append(topic.name)
            continue
        short = sum(int(f[key]) for f in finals) - counts.get(topic.name, 0)
        if short > 0:
            missing[topic.name] = short
    return missing, sorted(unverified)


class EavesdropperNode(RecorderNode):
    """The eavesdropper of a run plan: a :class:`~.recorder_node.RecorderNode` of the topics she taps, who audits
    her bag against the writers' counts and, with ``intercept_resend``, forwards what she measured.

    Parameters are those of :class:`~.recorder_node.RecorderNode`.
    """

    def __init__(self, context, plan: RunPlan, name: str, path, scenario=None, flush_period: float = 1.0,
                 resume: bool = False):
        super().__init__(context, plan, name, path, scenario, flush_period, resume)
        self.reported: dict[str, dict[str, str]] = {}  # writer node -> its latest status values
        self.steps: dict[str, tuple[int, int]] = {}  # link topic -> the first and last step recorded
        for t in plan.reads(name):
            if t.kind == "diagnostics":
                self.subscription(t, self.on_status)
        self.interceptor, self.forward_pubs = None, {}
        self.held: list[tuple[str, bytes]] = []  # what came to forward before her publishers had their readers
        if self.spec.intercept_resend:
            self._enable_intercept_resend(plan, self.recorded)

    def on_data(self, topic: str, data: bytes) -> None:
        """Record one raw message of ``topic`` and the step it carries; with intercept-resend also forward her
        collapsed copy."""
        super().on_data(topic, data)
        if len(data) >= 20:  # the step of a link packet (CDR: header, stamp, then the step)
            step = STEP.unpack_from(data, 12)[0]
            first, last = self.steps.get(topic, (step, step))
            self.steps[topic] = (min(first, step), max(last, step))
        if topic in self.forward_pubs:
            if self.ready:
                self.forward(topic, data)
            else:  # a BB84 exchange may start before she is ready; its receiver would miss what she sent now
                self.held.append((topic, data))

    def on_status(self, msg) -> None:
        """A node's status: keep its counts, the final one over any earlier one."""
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if self.reported.get(status.name, {}).get("final") != "true":
                self.reported[status.name] = values

    def audit(self) -> dict[str, str]:
        """What the recording lacks of what its writers said they published: ``missing`` (JSON, topic ->
        messages), ``unverified`` (JSON, the topics whose writers sent no final status: a killed process) and,
        where the kernel says, ``udp_drops`` (datagrams her process's sockets dropped: why packets went missing,
        see :mod:`~qsdc_ros.ros.transport.udp_sockets`)."""
        links = [t for t in self.plan.reads(self.plan_name) if t.kind == "link" and t.name in self.writer.counts]
        missing, unverified = missing_packets(links, self.reported, self.writer.counts)
        steps = {t: list(self.steps[t]) for t in missing if t in self.steps}  # what she has of those: first, last
        audit = {"missing": json.dumps(missing, sort_keys=True), "unverified": json.dumps(unverified),
                 "recorded_steps": json.dumps(steps, sort_keys=True)}
        drops = self.udp_drops()
        if drops is not None:
            audit["udp_drops"] = str(drops)
        return audit

    def on_ready(self) -> None:
        """Forward what she held back while her publishers were not matched yet."""
        held, self.held = self.held, []
        for topic, data in held:
            self.forward(topic, data)

    def _enable_intercept_resend(self, plan: RunPlan, tapped) -> None:
        """Measure every tapped copy (and BB84 qubit) once and forward what she found on the topic of the same
        link and kind that the plan has this node write."""
        spec = self.spec
        links = {(link.source, link.destination) for link in spec.links} or None
        seed = self.scenario.settings["seed"]
        self.interceptor = ATTACKERS[spec.attacker or "measure"](links, seed=seed, fraction=spec.fraction)
        self.exchange_interceptor = Bb84InterceptResend(links, seed=seed)
        out = {(t.kind, t.link): t for t in plan.writes(self.plan_name) if t.kind in FORWARDED}
        self.forward_kinds = {}
        for t in tapped:
            target = out.get((t.kind, t.link))
            if target is not None:
                self.forward_kinds[t.name] = t.kind
                self.forward_pubs[t.name] = self.publisher(target)

    def forward(self, topic: str, data: bytes) -> None:
        """Measure a tapped packet's twins (or a BB84 batch's qubits) and publish what she found on the
        intercepted topic; what she cannot read goes on unchanged."""
        if self.forward_kinds[topic] == "bb84_qubits":
            self._forward_qubits(topic, data)
            return
        try:
            msg = deserialize_message(data, ChannelPacket)
            pair = codec.decode_channel_packet(msg)
        except Exception:  # noqa: BLE001 - Eve forwards what she cannot read unchanged
            self.forward_pubs[topic].publish(data)
            return
        out = self.interceptor(int(msg.step), int(msg.source_der), int(msg.destination_der), pair)
        if out is pair:  # not taken: forwarded as it came (its tag, if any, intact)
            self.forward_pubs[topic].publish(data)
            return
        self.forward_pubs[topic].publish(codec.encode_channel_packet(out, msg.source_der, msg.destination_der,
                                                                     msg.step, codec.seconds_of(msg.stamp)))

    def _forward_qubits(self, topic: str, data: bytes) -> None:
        try:
            batch = bb84_codec.read_batch(data)
        except ExchangeRejected:
            self.forward_pubs[topic].publish(data)
            return
        out = self.exchange_interceptor(batch)
        self.forward_pubs[topic].publish(data if out is batch else bb84_codec.encode_batch(out))


def main(argv: list[str] | None = None) -> int:
    """``qsdc_eavesdropper`` (``qsdc eavesdropper``, ``ros2 run qsdc_ros qsdc_eavesdropper``): the eavesdropper of
    a run plan in this process, recording into ``--out DIR``; the exit status."""
    return host(parse("eavesdropper", argv), {"eavesdropper": EavesdropperNode})
