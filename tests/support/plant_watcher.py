"""A test's view of a running plant: /qsdc/plant/state followed from the test's process, and waits for what the
test checks (a rejoin, a disconnect, a log line), each with a generous deadline."""

from __future__ import annotations

import contextlib
import threading
import time

import rclpy
from qsdc_msgs.msg import PlantState
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message

from qsdc_ros.plan import topics
from qsdc_ros.ros.nodes.runtime import init_context
from qsdc_ros.ros.transport.qos import LOCKSTEP

from helpers import wait_for  # (tests/system/test_ros_hosts.py imports it from here too)


class PlantStateWatcher:
    """Follows /qsdc/plant/state of a run from this process (its own context in the run's domain)."""

    def __init__(self, domain_id: int):
        self.ctx = init_context(domain_id=domain_id)
        self.node = rclpy.create_node("state_watcher", context=self.ctx)
        self.latest: dict[str, float] = {}
        self.seen: dict[int, int] = {}  # step -> when (time.time_ns()) this process received its state
        self.node.create_subscription(PlantState, topics.PLANT_STATE, self._on_state, LOCKSTEP, raw=True)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _on_state(self, data: bytes) -> None:
        msg = deserialize_message(data, PlantState)
        self.seen.setdefault(int(msg.step), time.time_ns())
        self.latest = dict(zip(msg.names, msg.values, strict=True), step=msg.step)

    def _spin(self) -> None:
        while not self._stop.is_set():
            self.executor.spin_once(timeout_sec=0.05)

    def wait_for(self, what: str, predicate, timeout_s: float) -> dict:
        """Until ``predicate(latest row)`` holds (a generous ``timeout_s`` of wall time, then a failure)."""
        def hit():
            row = self.latest
            return row if row and predicate(row) else None

        return wait_for(what, hit, timeout_s, lambda: f"; last row at step {self.latest.get('step')}")

    def close(self) -> None:
        self._stop.set()
        self._thread.join()
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


@contextlib.contextmanager
def watched_run(plan, out):
    """A :class:`~qsdc_ros.ros.launch.launcher.RosRun` of ``plan`` started in a free domain (its wait on a thread),
    and a :class:`PlantStateWatcher` on it: ``(run, watcher)`` for the block; both stopped after it."""
    from qsdc_ros.ros.launch.isolation import free_domain
    from qsdc_ros.ros.launch.launcher import RosRun

    run = RosRun(plan, out)
    with free_domain() as domain_id:
        watcher = PlantStateWatcher(domain_id)
        try:
            run.start(domain_id)
            threading.Thread(target=run.wait, daemon=True).start()
            yield run, watcher
        finally:
            try:
                watcher.close()
            finally:
                run.stop()  # every process of the run, whatever the watcher did
