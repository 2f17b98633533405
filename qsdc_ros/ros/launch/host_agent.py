"""What a host's launcher hears of the rest of a run: its end, and whether the plant is still alive.

A host without the plant learns that the run is over from the plant's
announcement on ``/qsdc/run_end`` (transient local, so a host that subscribes
late still reads it), and that its peers vanished from the plant's ``/clock``
falling silent. The agent is a small rclpy node of its own in the launcher
process, spun on a background thread; it is an observer, not a node of the plan.
"""

from __future__ import annotations

import os
import threading
import time

import rclpy
from std_msgs.msg import String

from ...plan.model import RunPlan
from ...plan.run_end import RunEnd
from ..nodes.runtime import LIGHT_NODE, init_context, make_executor, shutdown
from ..transport.discovery import discovery_environment
from ..transport.message_types import message_class
from ..transport.qos import PROFILES, READER_PROFILES


class HostAgent:
    """Listens for the end of ``plan``'s run and for the plant's clock, from host ``host``.

    Attributes
    ----------
    end : RunEnd or None
        The run's end once the plant announced it.
    last_clock : float or None
        ``time.monotonic()`` of the latest /clock message (None before the first step).
    """

    def __init__(self, plan: RunPlan, host: str):
        self.plan = plan
        self.end: RunEnd | None = None
        self.last_clock: float | None = None
        self.step_time: float | None = None
        self.started = time.monotonic()
        os.environ.update(discovery_environment(plan))
        self.ctx = init_context(domain_id=plan.ros.domain_id)
        self.node = rclpy.create_node(f"qsdc_host_{host}", context=self.ctx, **LIGHT_NODE)
        (run_end,) = [t for t in plan.topics.values() if t.kind == "run_end"]
        (clock,) = [t for t in plan.topics.values() if t.kind == "clock"]
        self.node.create_subscription(message_class(run_end.type), run_end.name, self._on_end,
                                      READER_PROFILES[run_end.qos])
        self.node.create_subscription(message_class(clock.type), clock.name, self._on_clock, PROFILES[clock.qos],
                                      raw=True)
        self.executor = make_executor(self.ctx, "single")
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, name="host-agent", daemon=True)
        self._thread.start()

    def _on_end(self, msg: String) -> None:
        try:
            end = RunEnd.loads(msg.data)
        except ValueError:
            return
        if end.run_id == self.plan.run_id:
            self.end = end

    def _on_clock(self, data: bytes) -> None:
        self.last_clock = time.monotonic()

    def _spin(self) -> None:
        while not self._stop.is_set():
            self.executor.spin_once(timeout_sec=0.1)

    def silence(self) -> float:
        """Seconds since the plant was last heard (since the agent started, before the first step)."""
        return time.monotonic() - (self.last_clock if self.last_clock is not None else self.started)

    def close(self) -> None:
        """Stop listening and tear the node down."""
        self._stop.set()
        self._thread.join(timeout=5.0)
        shutdown(self.ctx, self.executor, [self.node])
