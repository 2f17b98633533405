"""False data injection on one channel link: forged packets, or replays of old ones.

The attacker listens to the genuine packets on link i>j to learn the step, and
for each genuine step-k packet publishes, on the same topic, ahead of the
genuine ones:

* ``forge``: packets for steps k+1..k+``lead`` whose twins encode a phase of its
  choice (equator states at ``phase``), claiming source i;
* ``replay``: the genuine packet of step k-``lag`` re-sent verbatim (a stale
  replay) and re-labelled as step k+1 (a replay with a new step number).

Against unauthenticated QSDC the forged packet of a step reaches the DER before
the genuine one, which is then refused as a duplicate. With per-link HMAC tags
(``--keystore``) every forged and re-labelled packet fails its tag, and
verbatim replays are refused as stale.
"""

from __future__ import annotations

import hashlib
import math

from qsdc_msgs.msg import ChannelPacket
from rclpy.serialization import deserialize_message, serialize_message

from ...control.signals import TwinPair
from ...plan.model import RunPlan
from ...quantum.states import qubit_state
from ..recording.audit import StepRanges, steps_key
from ..transport import codec, wire
from .command import parse
from .diagnostics import Status, published_key
from .hosting import host
from .plan_node import PlanNode

KINDS = ("forge", "replay")


class ForgerNode(PlanNode):
    """Publishes forged or replayed packets on the link its plan entry names.

    The plan entry gives ``attack`` (forge or replay), ``link`` and ``value``: the phase (rad, default 0)
    the forged twins encode, or the age (steps, default 50) of replayed packets. Forged packets are sent
    ``lead`` steps ahead.
    """

    def __init__(self, context, plan: RunPlan, name: str = "forger", lead: int = 3):
        super().__init__(context, plan, name)
        spec = self.spec
        if spec.attack not in KINDS:
            raise ValueError(f"unknown attack {spec.attack!r}; choose one of {KINDS}")
        if spec.link is None:
            raise ValueError(f"the plan gives {name} no link to attack")
        self.kind, self.source, self.destination = spec.attack, spec.link.source, spec.link.destination
        self.phase = float(spec.value) if spec.value is not None and self.kind == "forge" else 0.0
        self.lag = int(spec.value) if spec.value is not None and self.kind == "replay" else 50
        self.lead = lead
        (topic,) = [t for t in plan.writes(name) if t.kind == "link"]
        self.topic = topic.name
        self.pub = self.publisher(topic)
        self.sub = self.subscription(topic, self.on_genuine, raw=True)
        self.sent_until = -1
        self.history: dict[int, bytes] = {}
        self.own: set[bytes] = set()  # digests of what we published: our subscription hears it too
        self.published = 0
        self.sent_steps = StepRanges()  # the steps of what we published (stale replays among them)
        forged_state = qubit_state(0.5 * math.pi, self.phase)
        self.forged_pair = TwinPair(forged_state, forged_state)
        self.create_timer(0.05, self.check_ready)

    @classmethod
    def from_plan(cls, context, plan: RunPlan, name: str, out_dir, scenario, resume: bool = False) -> ForgerNode:
        """The forger ``name`` of ``plan`` (it needs neither the output folder nor the scenario)."""
        return cls(context, plan, name)

    def _publish(self, data: bytes) -> None:
        self.own.add(hashlib.sha1(data).digest())
        self.pub.publish(data)
        self.published += 1
        self.sent_steps.add(wire.step_of(data))

    def on_genuine(self, data: bytes) -> None:
        if hashlib.sha1(data).digest() in self.own:
            return
        msg = deserialize_message(data, ChannelPacket)
        step = int(msg.step)
        if step in self.history or step <= self.sent_until - self.lead - 1:
            return  # our own packet echoed back, or old news
        self.history[step] = data
        if self.kind == "forge":
            for ahead in range(max(step + 1, self.sent_until + 1), step + 1 + self.lead):
                forged = codec.encode_channel_packet(self.forged_pair, self.source, self.destination, ahead,
                                                     codec.seconds_of(msg.stamp))
                self._publish(serialize_message(forged))
            self.sent_until = max(self.sent_until, step + self.lead)
        elif step - self.lag in self.history:
            old = self.history.pop(step - self.lag)
            self._publish(old)                                 # verbatim: a stale step
            relabelled = deserialize_message(old, ChannelPacket)
            relabelled.step = step + 1                         # the same old states as the next step
            self._publish(serialize_message(relabelled))

    def status(self) -> Status:
        """What the attacker has injected (its health is that it runs: OK)."""
        return Status(message=f"{self.kind} on {self.source}>{self.destination}: published {self.published} "
                              f"packets on {self.topic}", values={"attack": self.kind, "link": f"{self.source}>"
                              f"{self.destination}", "packets_published": self.published,
                              published_key(self.destination): self.published})

    def final_values(self) -> dict[str, str]:
        """The steps of the packets it published (the link's recorders check their bags against them too)."""
        return {steps_key(self.topic): self.sent_steps.text()}

    def report(self) -> None:
        self.get_logger().info(f"{self.kind}: published {self.published} packets on {self.topic}")


def main(argv: list[str] | None = None) -> int:
    """``qsdc_forger`` (``qsdc forger``, ``ros2 run qsdc_ros qsdc_forger``): the forger of a run plan in this
    process, until SIGINT/SIGTERM; the exit status."""
    return host(parse("forger", argv), {"forger": ForgerNode})
