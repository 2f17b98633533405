"""The eavesdropper: a recorder of the channel links she taps, who checks her bag and may intercept and resend.

She records the links (and, with BB84 link keys, the exchanges) the plan has
her tap, as the run recorder records (:mod:`.recorder_node`). She reads
``/diagnostics`` only to check her bag against the steps each writer says it
published on each link (its final status): the bag's ``qsdc_audit`` record says
what it lacks, and why (:mod:`~qsdc_ros.ros.recording.audit`). With
``intercept_resend`` in her plan entry she also forwards a collapsed copy of
each packet on the topic its receiver reads instead, and, with BB84 link keys,
each qubit of the attacked links' exchanges measured in a random basis and
resent as found (:class:`~qsdc_ros.eve.intercept_resend.Bb84InterceptResend`,
as ``qsdc keys --intercept-resend``).
"""

from __future__ import annotations

from typing import Any

from qsdc_msgs.msg import ChannelPacket
from rclpy.serialization import deserialize_message

from ...eve.intercept_resend import ATTACKERS, Bb84InterceptResend, InterceptResend
from ...plan.model import RunPlan
from ...security.der_exchange import ExchangeRejected
from ..transport import bb84_codec, codec
from .command import parse
from .hosting import host
from .recorder_node import RecorderNode

#: the kinds of topics she forwards with intercept-resend (the classical exchange messages she only reads: their
#: tags stop her changing them)
FORWARDED = ("link", "bb84_qubits")


class EavesdropperNode(RecorderNode):
    """The eavesdropper of a run plan: a :class:`~.recorder_node.RecorderNode` of the topics she taps, who audits
    her bag against the steps the writers list and, with ``intercept_resend``, forwards what she measured.

    Parameters are those of :class:`~.recorder_node.RecorderNode`.
    """

    def __init__(self, context, plan: RunPlan, name: str, path, scenario=None, flush_period: float = 1.0,
                 resume: bool = False):
        super().__init__(context, plan, name, path, scenario, flush_period, resume)
        for t in plan.reads(name):
            if t.kind == "diagnostics":
                self.subscription(t, self.take_statuses)
        self.interceptor: InterceptResend | None = None
        self.forward_pubs: dict[str, Any] = {}  # topic -> rclpy publisher
        self.held_back: list[tuple[str, bytes]] = []  # what came to forward before her publishers had readers
        if self.spec.intercept_resend:
            self._enable_intercept_resend(plan, self.recorded)

    def on_data(self, topic: str, data: bytes) -> None:
        """Record one raw message of ``topic``; with intercept-resend also forward her collapsed copy."""
        super().on_data(topic, data)
        if topic in self.forward_pubs:
            if self.ready:
                self.forward(topic, data)
            else:  # a BB84 exchange may start before she is ready; its receiver would miss what she sent now
                self.held_back.append((topic, data))

    def on_ready(self) -> None:
        """Forward what she held back while her publishers were not matched yet."""
        held, self.held_back = self.held_back, []
        for topic, data in held:
            self.forward(topic, data)

    def _enable_intercept_resend(self, plan: RunPlan, tapped) -> None:
        """Measure every tapped copy (and BB84 qubit) once and forward what she found on the topic of the same
        link and kind that the plan has this node write."""
        spec = self.spec
        links = {(link.source, link.destination) for link in spec.links} or None
        seed = self.scenario.settings.seed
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
        except Exception:
            self.forward_pubs[topic].publish(data)
            return
        assert self.interceptor is not None  # the channel topics are forwarded only with intercept-resend on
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
