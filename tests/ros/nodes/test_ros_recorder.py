"""The recorder node keeps what it falls behind on, and records its backlog before it closes."""

from __future__ import annotations

import time

import pytest
import rclpy
from qsdc_msgs.msg import ChannelPacket
from rclpy.executors import SingleThreadedExecutor

from qsdc_ros.control.signals import TwinPair
from qsdc_ros.plan import build_plan, topics
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.ros.nodes.eavesdropper_node import EavesdropperNode
from qsdc_ros.ros.nodes.hosting import finish
from qsdc_ros.ros.nodes.runtime import init_context, spin_until
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.ros.transport import codec
from qsdc_ros.ros.transport.qos import LOCKSTEP

from timing import deadline

pytestmark = pytest.mark.ros

BACKLOG = 3 * LOCKSTEP.depth  # more unread samples than a KEEP_LAST reader of the lockstep depth could hold


def test_a_recorder_that_falls_behind_loses_nothing(ros_domain, tmp_path):
    domain_id, _env = ros_domain
    ctx = init_context(domain_id=domain_id)
    topic = topics.channel_topic(1, 2)
    plan = build_plan("three-node", "qsdc", links="1>2", recorder=False)
    recorder = EavesdropperNode(ctx, plan, "eavesdropper", tmp_path / "eve.mcap")
    sender = rclpy.create_node("sender", context=ctx)
    pub = sender.create_publisher(ChannelPacket, topic, LOCKSTEP)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(recorder)
    executor.add_node(sender)
    try:
        assert spin_until(executor, lambda: recorder.ready and pub.get_subscription_count() >= 1, deadline(20))
        rho = qubit_state(1.0, 0.5)
        for step in range(BACKLOG):  # the recorder is not spun meanwhile: it falls BACKLOG messages behind
            pub.publish(codec.encode_channel_packet(TwinPair(rho, rho), 1, 2, step, 0.01 * step))
            time.sleep(0.001)
        assert pub.wait_for_all_acked(rclpy.duration.Duration(seconds=10))
        executor.remove_node(sender)
        sender.destroy_node()  # the writers leave first, as in a run's stop order
        # the event the drain waits for: the recorder sees the writer go (else it would wait BUSY_IDLE_S s for it)
        assert spin_until(executor, lambda: not recorder.busy(), deadline(120)), \
            "the recorder never saw the writer leave"
        finish(executor, [recorder])  # what a SIGINT does before the file is closed
        recorder.close()
    finally:
        executor.shutdown()
        rclpy.shutdown(context=ctx)
    recording = Recording(tmp_path / "eve.mcap")
    assert recording.complete and recording.count(topic) == BACKLOG
