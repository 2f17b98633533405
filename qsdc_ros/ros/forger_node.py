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
from rclpy.node import Node
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import String

from ..control.signals import TwinPair
from ..quantum.states import qubit_state
from . import codec, topics
from .isolation import ready_token
from .node_main import LIGHT_NODE, wait_for_acks
from .qos import LATCHED, LOCKSTEP

KINDS = ("forge", "replay")


class ForgerNode(Node):
    """Publishes forged or replayed packets on ``source>destination``.

    Parameters
    ----------
    kind : {"forge", "replay"}
    source, destination : int
        The attacked link.
    phase : float
        Phase (rad) the forged twins encode.
    lead : int
        How many steps ahead forged packets are sent.
    lag : int
        Age (steps) of replayed packets.
    """

    def __init__(self, context, kind: str, source: int, destination: int, phase: float = 0.0, lead: int = 3,
                 lag: int = 50):
        super().__init__("qsdc_forger", context=context, **LIGHT_NODE)
        if kind not in KINDS:
            raise ValueError(f"unknown attack {kind!r}; choose one of {KINDS}")
        self.kind, self.source, self.destination = kind, source, destination
        self.phase, self.lead, self.lag = phase, lead, lag
        topic = topics.channel_topic(source, destination)
        self.pub = self.create_publisher(ChannelPacket, topic, LOCKSTEP)
        self.sub = self.create_subscription(ChannelPacket, topic, self.on_genuine, LOCKSTEP, raw=True)
        self.ready_pub = self.create_publisher(String, topics.READY, LATCHED)
        self.ready = False
        self.sent_until = -1
        self.history: dict[int, bytes] = {}
        self.own: set[bytes] = set()  # digests of what we published: our subscription hears it too
        self.published = 0
        forged_state = qubit_state(0.5 * math.pi, phase)
        self.forged_pair = TwinPair(forged_state, forged_state)
        self.create_timer(0.05, self.check_ready)

    def check_ready(self) -> None:
        # ready once the receiver listens to us and the sender's packets reach us
        if not self.ready and self.pub.get_subscription_count() >= 2 and self.sub.get_publisher_count() >= 2:
            self.ready = True
            self.ready_pub.publish(String(data=ready_token("forger")))

    def _publish(self, data: bytes) -> None:
        self.own.add(hashlib.sha1(data).digest())
        self.pub.publish(data)
        self.published += 1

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

    def finish(self, executor, timeout_s: float = 2.0) -> None:
        """Before shutting down: wait until the receiver has acknowledged every packet we injected."""
        if wait_for_acks([self.pub], timeout_s):
            self.get_logger().warning("not every injected packet was acknowledged before shutdown")

    def report(self) -> None:
        self.get_logger().info(f"{self.kind}: published {self.published} packets on "
                               f"{topics.channel_topic(self.source, self.destination)}")
