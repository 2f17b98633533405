"""A channel packet published in one process arrives intact in another (real rclpy, own Context)."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import rclpy
from qsdc_msgs.msg import ChannelPacket
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from qsdc_ros.plan.topics import channel_topic
from qsdc_ros.ros.transport.codec import decode_channel_packet, seconds_of

from helpers import stop_process
from ros_channel_publisher import sample_pair
from timing import deadline

pytestmark = pytest.mark.ros


def test_channel_packet_crosses_processes_unchanged(ros_domain):
    domain_id, env = ros_domain
    seed = 4242
    child = subprocess.Popen([sys.executable, str(Path(__file__).parents[2] / "support" / "ros_channel_publisher.py"),
                              str(domain_id), str(seed)], env=env, stdin=subprocess.PIPE)
    try:
        ctx = Context()
        rclpy.init(context=ctx, domain_id=domain_id)
        try:
            node = rclpy.create_node("test_channel_subscriber", context=ctx)
            received = []
            qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
            node.create_subscription(ChannelPacket, channel_topic(1, 2), received.append, qos)
            executor = SingleThreadedExecutor(context=ctx)
            executor.add_node(node)
            end = time.monotonic() + deadline(30.0)
            while not received and time.monotonic() < end and child.poll() is None:
                executor.spin_once(timeout_sec=0.1)
            executor.shutdown()
            node.destroy_node()
        finally:
            rclpy.shutdown(context=ctx)
    finally:
        child.stdin.close()  # the publisher's cue to leave (on a loaded host it may still be starting: then killed)
        try:
            child.wait(timeout=deadline(30))
        except subprocess.TimeoutExpired:
            pass
        finally:
            stop_process(child, signal.SIGKILL)
    assert received, f"no channel packet arrived from the publisher process within {deadline(30):.0f} s"
    msg = received[0]
    assert (msg.source_der, msg.destination_der, msg.step) == (1, 2, 7)
    assert seconds_of(msg.stamp) == pytest.approx(0.07, abs=1e-9)
    pair = decode_channel_packet(msg, expected_source=1, expected_destination=2)
    sent = sample_pair(seed)
    np.testing.assert_array_equal(pair.first, sent.first)
    np.testing.assert_array_equal(pair.second, sent.second)
    assert child.returncode == 0
