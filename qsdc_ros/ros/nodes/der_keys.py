"""The BB84 part of a DER node (``link_keys = bb84``): its exchange topics from the run plan, bytes in and out.

Before it announces ready, a DER runs the exchanges of its links
(:class:`~qsdc_ros.security.der_exchange.DerKeyExchange`): the sender's end on
every outgoing link, the receiver's on every incoming one. Qubits travel on
``/qsdc/bb84/qubits/der<i>_to_der<j>`` (``qsdc_msgs/QubitBatch``; with
intercept-resend through the eavesdropper, ``/qsdc/intercepted/bb84/...``), the
classical messages DER i sends DER j on ``/qsdc/bb84/classical/der<i>_to_der<j>``
(``qsdc_msgs/KeyExchangeMessage``). Once all have ended, the DER publishes its
outcomes on ``/qsdc/bb84/results`` (JSON, no key material) for the plant's
``keys.json`` and notes, and its controller is built with the final keys; a
link whose exchange aborted is refused. What arrives malformed is rejected with
its reason and counted with the DER's other rejected packets, never raised.

During the run a DER answers a restarted neighbour's request (its hellos carry a
session token new with every process): it runs both exchanges with it again and
logs how they ended; the same seed gives the same keys, which it keeps using.
"""

from __future__ import annotations

import json
import secrets
import time
from typing import Any

from std_msgs.msg import String

from ...security.bb84 import Bb84Config
from ...security.bb84_messages import QubitBatch
from ...security.der_exchange import DerKeyExchange, ExchangeRejected
from ...security.link_keys import LinkKeys
from ..transport import bb84_codec


class DerKeys:
    """The exchanges of the DER node ``node``: publishers and subscriptions of its plan's BB84 topics.

    Parameters
    ----------
    node : DerNode
        Its ``publisher``, ``subscription``, ``reject`` and logger are used.
    plan : RunPlan
    name : str
        The DER's node in the plan.
    scenario : Scenario
        Seed, ``key_seed``, ``bb84_qubits`` and ``channel_noise`` come from its settings.
    keystore : Keystore, optional
        Pre-shared keys that authenticate the classical messages (default: derived from ``key_seed``).
    """

    def __init__(self, node, plan, name: str, scenario, keystore=None):
        self.node = node
        s = scenario.settings
        auth = LinkKeys.from_keystore(keystore) if keystore is not None else \
            LinkKeys.pre_shared(s.key_seed, scenario.communication_edges)
        self.qubit_pubs: dict[int, Any] = {}  # destination -> rclpy publisher
        self.message_pubs: dict[int, Any] = {}
        self.result_pub: Any = None
        for topic in plan.writes(name):
            if topic.kind == "bb84_qubits":
                self.qubit_pubs[topic.link.destination] = node.publisher(topic)
            elif topic.kind == "bb84_classical":
                self.message_pubs[topic.link.destination] = node.publisher(topic)
            elif topic.kind == "bb84_result":
                self.result_pub = node.publisher(topic)
        senders: list[int] = []
        for topic in plan.reads(name):
            j = topic.link.source if topic.link is not None else None
            if topic.kind == "bb84_qubits":
                assert j is not None  # a BB84 topic is a link's
                senders.append(j)
                node.subscription(topic, lambda data, j=j, t=topic.name: self.on_qubits(j, t, data), raw=True)
            elif topic.kind == "bb84_classical":
                node.subscription(topic, lambda data, j=j, t=topic.name: self.on_message(j, t, data), raw=True)
        if self.result_pub is None:
            raise ValueError(f"the plan gives {name} no bb84_result topic to report its exchanges on")
        self.exchange = DerKeyExchange(node.der_id, self.qubit_pubs, senders,
                                       Bb84Config(qubits=s.bb84_qubits, channel_noise=s.channel_noise),
                                       s.seed, auth, timeout_s=0.5 * plan.lockstep.startup_timeout,
                                       session=secrets.token_hex(8))
        self.link_keys: LinkKeys | None = None  # once every exchange ended
        self.sent = 0

    # --- inputs -----------------------------------------------------------------------------
    def on_qubits(self, source: int, topic: str, data: bytes) -> None:
        """A qubit batch as it came off the wire from DER ``source``'s link."""
        self._take(topic, lambda: self.exchange.on_batch(source, bb84_codec.read_batch(data)))

    def on_message(self, peer: int, topic: str, data: bytes) -> None:
        """A classical message as it came off the wire from DER ``peer``."""
        self._take(topic, lambda: self.exchange.on_message(peer, bb84_codec.read_message(data)))

    def _take(self, topic: str, handle) -> None:
        """Decode and hand over what came on ``topic`` (``handle()``); send the replies, or count the rejection."""
        self.node.last_packet = time.monotonic()
        try:
            self._send(handle())
        except ExchangeRejected as exc:
            self.node.reject(topic, exc.reason, str(exc))

    # --- the exchange ---------------------------------------------------------------------------
    def poll(self) -> bool:
        """Drive the exchanges (the node's topics are matched, so it may send); True once all have ended and the
        outcome is published (``link_keys`` is then set). Once ready, the node calls it on to answer restarted
        neighbours."""
        self._send(self.exchange.poll(time.monotonic()))
        if self.link_keys is not None:
            self._renewed()
            return True
        if not self.exchange.done:
            return False
        self.link_keys = self.exchange.link_keys()
        log = self.node.get_logger()
        for (i, j), r in self.exchange.results().items():
            if r.status == "ok":
                log.info(f"BB84 on link {i}>{j}: QBER {r.qber:.4f}, {r.sifted_bits} sifted, {r.final_bits} final "
                         f"bits")
            else:
                log.error(f"link {i}>{j} refuses to start: {r.reason}")
        self.result_pub.publish(String(data=json.dumps(self.exchange.report())))
        return True

    def _renewed(self) -> None:
        """Log how the exchanges a restarted neighbour asked for ended; the keys in use stay as they are."""
        log = self.node.get_logger()
        assert self.link_keys is not None  # poll() calls this once they are set
        for (i, j), r in self.exchange.take_renewed():
            if r.status != "ok":
                log.error(f"BB84 again on link {i}>{j} at a restarted neighbour's request: aborted ({r.reason}); "
                          f"the link keeps its key")
            elif self.link_keys.secrets.get((i, j)) == r.key:
                log.info(f"BB84 again on link {i}>{j} at a restarted neighbour's request: the same key "
                         f"(QBER {r.qber:.4f})")
            else:
                log.error(f"BB84 again on link {i}>{j} at a restarted neighbour's request gave another key; the "
                          f"link keeps the one in use")

    def starting(self) -> str:
        """What the exchange still waits for, as a phrase."""
        done, total = self.exchange.progress()
        return f"BB84 key exchange: {done} of {total} links done"

    def _send(self, out) -> None:
        for j, m in out:
            if isinstance(m, QubitBatch):
                self.qubit_pubs[j].publish(bb84_codec.encode_batch(m))
            else:
                self.message_pubs[j].publish(bb84_codec.encode_message(m))
            self.sent += 1
