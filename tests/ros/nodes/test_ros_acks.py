"""The acknowledgements a stopping process waits for: every publisher of the stage at once, one budget."""

from __future__ import annotations

import time

import pytest

from qsdc_ros.ros.nodes.runtime import wait_for_acks

pytestmark = pytest.mark.ros


class Publisher:
    """A stand-in with rclpy's ``wait_for_all_acked``: acknowledged ``after_s`` s from now (never if None)."""

    def __init__(self, name: str, after_s: float | None):
        self.topic_name, self.due = name, None if after_s is None else time.monotonic() + after_s

    def wait_for_all_acked(self, timeout) -> bool:
        limit = time.monotonic() + timeout.nanoseconds / 1e9
        while self.due is None or time.monotonic() < self.due:
            if time.monotonic() >= limit:
                return False
            time.sleep(0.001)
        return True


def test_a_reader_that_never_acknowledges_holds_up_only_its_own_writer():
    stuck = Publisher("/qsdc/channel/der1_to_der2", None)  # first in the list: it used to take the whole budget
    others = [Publisher(f"/qsdc/channel/der{i}_to_der1", 0.05 * (i % 5)) for i in range(2, 52)]
    started = time.monotonic()
    late = wait_for_acks([stuck, *others], timeout_s=1.0)
    assert late == [stuck]  # the last of fifty got its acknowledgement as the first would have
    assert time.monotonic() - started >= 1.0  # and the stuck one had the whole budget


def test_all_acknowledged_returns_at_once_and_an_empty_list():
    started = time.monotonic()
    assert wait_for_acks([Publisher("/a", 0.0), Publisher("/b", 0.0)], timeout_s=10.0) == []
    assert time.monotonic() - started < 5.0


def test_readers_still_catching_up_are_waited_for_past_the_idle_limit_and_a_stuck_one_is_not():
    """A recorder that fell behind acknowledges its writers one after another (each when it got what its full
    socket had dropped): with ``limit_s`` the writers wait while that goes on, past ``timeout_s``, and still
    leave ``timeout_s`` after the last acknowledgement when one reader never answers."""
    catching_up = [Publisher(f"/qsdc/channel/der{i}_to_der1", 0.2 * i) for i in range(1, 6)]  # the last at 1 s
    stuck = Publisher("/qsdc/channel/der9_to_der1", None)
    started = time.monotonic()
    late = wait_for_acks([stuck, *catching_up], timeout_s=0.5, limit_s=30.0)
    waited = time.monotonic() - started
    assert late == [stuck]
    assert 1.5 <= waited < 10.0  # 0.5 s after the last acknowledgement (1 s), far from the 30 s limit
    slow = [Publisher(f"/qsdc/channel/der{i}_to_der2", 0.15 * i) for i in range(1, 21)]  # one every 0.15 s, to 3 s
    started = time.monotonic()
    late = wait_for_acks(slow, timeout_s=0.5, limit_s=1.25)
    assert 1.25 <= time.monotonic() - started < 4.0 and late == slow[-len(late):] and 8 <= len(late) <= 14
