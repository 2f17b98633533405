"""qsdc replay republishes a recording with its original relative timing."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import pytest

rclpy = pytest.importorskip("rclpy")
from rclpy.executors import SingleThreadedExecutor  # noqa: E402

from qsdc_msgs.msg import ChannelPacket  # noqa: E402
from qsdc_ros.ros.mcap_io import Recording  # noqa: E402
from qsdc_ros.ros.node_main import init_context  # noqa: E402
from qsdc_ros.ros.qos import LOCKSTEP  # noqa: E402
from qsdc_ros.ros.replay import replay  # noqa: E402

pytestmark = pytest.mark.ros
BAG = Path(__file__).resolve().parent.parent / "bags" / "three-node-qsdc" / "eve"
TOPIC = "/qsdc/channel/der1_to_der2"


def test_replay_publishes_every_message_with_the_recorded_timing(ros_domain):
    domain_id, _env = ros_domain
    recorded = [m for _t, m in Recording(BAG).iter([TOPIC])]
    span = (recorded[-1].log_time - recorded[0].log_time) / 1e9
    ctx = init_context(domain_id=domain_id)
    node = rclpy.create_node("replay_listener", context=ctx)
    arrivals = []
    node.create_subscription(ChannelPacket, TOPIC, lambda msg: arrivals.append((time.monotonic(), msg.step)), LOCKSTEP)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    done = threading.Event()

    def spin():
        while not done.is_set():
            executor.spin_once(timeout_sec=0.05)

    spinner = threading.Thread(target=spin)
    spinner.start()
    try:
        rate = 2.0
        counts = replay(BAG, rate=rate, topics=[TOPIC], wait_s=2.0, domain_id=domain_id)
        deadline = time.monotonic() + 10
        while len(arrivals) < len(recorded) and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        done.set()
        spinner.join()
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    assert counts == {TOPIC: len(recorded)} and len(arrivals) == len(recorded)
    assert [s for _t, s in arrivals] == sorted(s for _t, s in arrivals)
    took = arrivals[-1][0] - arrivals[0][0]
    assert took == pytest.approx(span / rate, rel=0.25)


def test_replay_refuses_an_unknown_topic():
    with pytest.raises(ValueError, match="has no topic /nope"):
        replay(BAG, topics=["/nope"])
