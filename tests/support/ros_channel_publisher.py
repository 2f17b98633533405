"""Child process of test_ros_channel: publishes one channel packet on a fresh ROS domain.

Usage: python ros_channel_publisher.py DOMAIN_ID SEED
"""

import sys

import numpy as np
import rclpy
from qsdc_msgs.msg import ChannelPacket
from rclpy.context import Context
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from qsdc_ros.control.signals import TwinPair
from qsdc_ros.plan.topics import channel_topic
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.ros.transport.codec import encode_channel_packet


def sample_pair(seed: int) -> TwinPair:
    rng = np.random.default_rng(seed)
    return TwinPair(qubit_state(rng.uniform(0, np.pi), rng.uniform(-np.pi, np.pi), rng.uniform(0.1, 1)),
                    qubit_state(rng.uniform(0, np.pi), rng.uniform(-np.pi, np.pi), rng.uniform(0.1, 1)))


def main() -> int:
    domain_id, seed = int(sys.argv[1]), int(sys.argv[2])
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    try:
        node = rclpy.create_node("test_channel_publisher", context=ctx)
        qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        pub = node.create_publisher(ChannelPacket, channel_topic(1, 2), qos)
        pub.publish(encode_channel_packet(sample_pair(seed), 1, 2, 7, 0.07))
        # stay alive until the parent has received it and closes our stdin
        sys.stdin.read()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    return 0


if __name__ == "__main__":
    sys.exit(main())
