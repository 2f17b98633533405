"""Recording topics to MCAP: the eavesdropper (channel links) and the run recorder (everything else).

Both subscribe raw (the CDR bytes as published, never deserialized) and write
them as rosbag2 does, so Foxglove and ``rosbags`` open the files. The file is
flushed every ``flush_period`` seconds: a killed recorder leaves a file
readable up to its last flush; on SIGINT or SIGTERM it is closed cleanly.
"""

from __future__ import annotations

import time

from rclpy.node import Node
from std_msgs.msg import String

from . import topics as topic_names
from .mcap_io import RosbagMcapWriter, message_class
from .node_main import LIGHT_NODE
from .qos import LATCHED, LOCKSTEP, qos_yaml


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
    """

    def __init__(self, context, name: str, path, topics, metadata: dict, ready_name: str,
                 flush_period: float = 1.0):
        super().__init__(name, context=context, **LIGHT_NODE)
        self.writer = RosbagMcapWriter(path, topics, qos_yaml(LOCKSTEP), metadata)
        self.subscriptions_by_topic = {}
        for topic, type_name in topics:
            self.subscriptions_by_topic[topic] = self.create_subscription(
                message_class(type_name), topic, lambda data, topic=topic: self.on_data(topic, data), LOCKSTEP,
                raw=True)
        self.ready_pub = self.create_publisher(String, topic_names.READY, LATCHED)
        self.ready_name, self.ready = ready_name, False
        self.create_timer(flush_period, self.writer.flush)
        self.create_timer(0.05, self.check_ready)

    def on_data(self, topic: str, data: bytes) -> None:
        self.writer.add(topic, data, time.time_ns())

    def check_ready(self) -> None:
        if not self.ready and all(s.get_publisher_count() >= 1 for s in self.subscriptions_by_topic.values()):
            self.ready = True
            self.ready_pub.publish(String(data=self.ready_name))

    def close(self) -> None:
        self.writer.close()
