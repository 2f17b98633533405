"""qsdc replay republishes a recording with its original relative timing."""

from __future__ import annotations

import sys
import threading
import time
from pathlib import Path

import pytest
import rclpy
from qsdc_msgs.msg import ChannelPacket
from rclpy.executors import SingleThreadedExecutor

from qsdc_ros.ros.nodes.runtime import init_context
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.ros.tools.replay import replay
from qsdc_ros.ros.transport.qos import LOCKSTEP

from timing import deadline

pytestmark = pytest.mark.ros
BAG = Path(__file__).resolve().parents[3] / "bags" / "three-node-qsdc" / "eve"
TOPIC = "/qsdc/channel/der1_to_der2"


class SleepClock:
    """``replay``'s clock in this test: ``monotonic()`` advances only by what ``sleep()`` slept (it really sleeps),
    so the time it reads at each publish is the schedule replay keeps, however late a loaded machine runs it."""

    def __init__(self):
        self.now = 0.0

    def monotonic(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        time.sleep(seconds)
        self.now += seconds


def test_replay_publishes_every_message_with_the_recorded_timing(ros_domain, monkeypatch):
    """Every message arrives, in the recorded order; each is published when its recorded time (over ``rate``) has
    passed on replay's clock, and never earlier on the wall clock."""
    from rclpy.publisher import Publisher

    domain_id, _env = ros_domain
    recording = Recording(BAG)
    recorded = [m for _t, m in recording.iter([TOPIC])]
    steps = [msg.step for _t, msg in recording.decoded([TOPIC])]
    clock, published = SleepClock(), []
    monkeypatch.setattr(sys.modules[replay.__module__], "time", clock)
    real_publish = Publisher.publish

    def publish(self, msg):
        if self.topic_name == TOPIC:
            published.append(clock.now)
        real_publish(self, msg)

    monkeypatch.setattr(Publisher, "publish", publish)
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
        called = time.monotonic()
        # a generous wait for the listener's match: replay starts as soon as it is there
        counts = replay(BAG, rate=rate, topics=[TOPIC], wait_s=deadline(60.0), domain_id=domain_id)
        end = time.monotonic() + deadline(60)
        while len(arrivals) < len(recorded) and time.monotonic() < end:
            time.sleep(0.05)
    finally:
        done.set()
        spinner.join()
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    assert counts == {TOPIC: len(recorded)} and len(arrivals) == len(published) == len(recorded)
    assert [s for _t, s in arrivals] == steps  # the recorded order
    due = [(m.log_time - recorded[0].log_time) / 1e9 / rate for m in recorded]
    assert due[-1] > 0.5  # the recording spans time: the schedule is not trivially met
    # on replay's clock each message goes out at its recorded offset from the first, over the rate
    assert [t - published[0] for t in published] == pytest.approx(due, abs=1e-6)
    # and on the wall clock never earlier (replay really slept that long), however late the machine ran it
    assert all(arrived - called >= offset - 1e-3 for (arrived, _s), offset in zip(arrivals, due, strict=True))


def test_replay_refuses_an_unknown_topic():
    with pytest.raises(ValueError, match="has no topic /nope"):
        replay(BAG, topics=["/nope"])
