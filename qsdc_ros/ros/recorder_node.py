"""Recording topics to MCAP: the eavesdropper (channel links) and the run recorder (everything else).

Both subscribe raw (the CDR bytes as published, never deserialized) and write
them as rosbag2 does, so Foxglove and ``rosbags`` open the files. The file is
flushed every ``flush_period`` seconds: a killed recorder leaves a file
readable up to its last flush; on SIGINT or SIGTERM it first records what is
still queued (``finish``), then closes the file cleanly. Subscriptions keep
all samples (``RECORDING`` QoS), so a recorder that falls behind catches up
instead of losing the oldest.
"""

from __future__ import annotations

import time

from rclpy.node import Node
from std_msgs.msg import String

from . import topics as topic_names
from .mcap_io import RosbagMcapWriter, message_class
from .isolation import ready_token
from .node_main import LIGHT_NODE, spin_until_quiet, unmatched
from .qos import LATCHED, LOCKSTEP, RECORDING, qos_yaml


class RecorderNode(Node):
    """Writes ``topics`` (list of (topic, type)) to ``path``; announces ``ready_name`` once all are matched.

    Parameters
    ----------
    context : rclpy.context.Context
    name : str
        Node name (``qsdc_eavesdropper`` or ``qsdc_recorder``).
    path : path-like
        MCAP file to write.
    topics : list of (str, str)
    metadata : dict
        Stored in the file's ``qsdc_run`` metadata record (scenario, controller, seed, ...).
    ready_name : str
        What to publish on /qsdc/ready when every topic has a publisher.
    flush_period : float
        Seconds between flushes.
    expected_writers : dict of str to int, optional
        Writers a topic must have matched before the node is ready (default 1 each).
    """

    def __init__(self, context, name: str, path, topics, metadata: dict, ready_name: str,
                 flush_period: float = 1.0, expected_writers: dict | None = None):
        super().__init__(name, context=context, **LIGHT_NODE)
        self.writer = RosbagMcapWriter(path, topics, qos_yaml(LOCKSTEP), metadata)
        self.subscriptions_by_topic = {}
        for topic, type_name in topics:
            self.subscriptions_by_topic[topic] = self.create_subscription(
                message_class(type_name), topic, lambda data, topic=topic: self.on_data(topic, data), RECORDING,
                raw=True)
        self.ready_pub = self.create_publisher(String, topic_names.READY, LATCHED)
        self.ready_name, self.ready = ready_name, False
        self.expected_writers = {t: (expected_writers or {}).get(t, 1) for t in self.subscriptions_by_topic}
        self.interceptor, self.forward_pubs = None, {}
        self.last_data = time.monotonic()
        self.create_timer(flush_period, self.writer.flush)
        self.create_timer(0.05, self.check_ready)

    def on_data(self, topic: str, data: bytes) -> None:
        """Write one raw message of ``topic``; with intercept-resend also forward Eve's collapsed copy."""
        self.writer.add(topic, data, time.time_ns())
        self.last_data = time.monotonic()
        if self.interceptor is not None:
            self.forward(topic, data)

    def enable_intercept_resend(self, seed: int) -> None:
        """Measure every tapped copy once and forward the collapsed pair on the intercepted topic."""
        from qsdc_msgs.msg import ChannelPacket

        from ..security.intercept_resend import InterceptResend

        self.interceptor = InterceptResend(seed=seed)
        self.forward_pubs = {}
        for topic in self.subscriptions_by_topic:
            out = topic.replace(topic_names.CHANNEL_PREFIX, topic_names.INTERCEPTED_PREFIX, 1)
            self.forward_pubs[topic] = self.create_publisher(ChannelPacket, out, LOCKSTEP)

    def forward(self, topic: str, data: bytes) -> None:
        """Measure a tapped packet's twins and publish the collapsed pair on the intercepted topic."""
        from qsdc_msgs.msg import ChannelPacket
        from rclpy.serialization import deserialize_message

        from . import codec

        try:
            msg = deserialize_message(data, ChannelPacket)
            pair = codec.decode_channel_packet(msg)
        except Exception:  # noqa: BLE001 - Eve forwards what she cannot read unchanged
            self.forward_pubs[topic].publish(data)
            return
        out = self.interceptor(int(msg.step), int(msg.source_der), int(msg.destination_der), pair)
        self.forward_pubs[topic].publish(codec.encode_channel_packet(out, msg.source_der, msg.destination_der,
                                                                     msg.step, codec.seconds_of(msg.stamp)))

    def check_ready(self) -> None:
        """Announce ready once every tapped topic has its publisher (and every forwarding topic its reader)."""
        if not self.ready and not unmatched([(p, 1) for p in self.forward_pubs.values()],
                                            [(s, self.expected_writers[t]) for t, s in self.subscriptions_by_topic.items()]):
            self.ready = True
            self.ready_pub.publish(String(data=ready_token(self.ready_name)))

    def finish(self, executor, quiet_s: float = 0.3, limit_s: float = 8.0) -> None:
        """Record what is still queued: spin until no message came for ``quiet_s`` s (at most ``limit_s`` s;
        the launcher's grace period before SIGKILL is 10 s)."""
        before = sum(self.writer.counts.values())
        if not spin_until_quiet(executor, lambda: self.last_data, quiet_s, limit_s):
            self.get_logger().warning(f"still receiving after {limit_s:g} s of shutdown; closing anyway")
        recorded = sum(self.writer.counts.values()) - before
        if recorded:
            self.get_logger().info(f"recorded {recorded} queued messages while shutting down")

    def close(self) -> None:
        """Finish the MCAP file (summary and footer)."""
        self.writer.close()
