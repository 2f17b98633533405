"""``/diagnostics``: what every node of a run says about its health, once a second of wall time.

Each plan node that the plan lists as a writer of the diagnostics topic
publishes one ``diagnostic_msgs/DiagnosticArray`` with one
``DiagnosticStatus`` per second: ``name`` is the node's plan name (``der3``,
``plant``), ``hardware_id`` where it runs (``host/process``), ``message`` one
line a person reads, ``values`` the numbers behind it. The node says what its
status is (:meth:`PlanNode.status`); this module adds what every node shares
(readiness, the tick) and builds the message. It is a timer, off the
per-step path.

Levels (diagnostic_msgs' OK / WARN / ERROR) are judged over the last period, so
a node that recovers goes back to OK; the values carry the totals:

* OK: the node does its job; while it starts, also for up to ``STARTUP_GRACE_S``.
* WARN: it works, but something is off: packets rejected, a neighbour missed a
  step, a DER not answering the plant, a recorder ``BEHIND_S`` behind, a node
  still not ready after the grace period.
* ERROR: it cannot do its job as meant: packets failing authentication (an
  injection), no DER answering the plant, a recorder so far behind that it may
  not finish before it is stopped.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

OK, WARN, ERROR, STALE = 0, 1, 2, 3
LEVEL_NAMES = {OK: "OK", WARN: "WARN", ERROR: "ERROR", STALE: "STALE"}
#: seconds a node may wait for its endpoints before "not ready" is a warning
STARTUP_GRACE_S = 10.0
#: seconds between two statuses of a node
PERIOD_S = 1.0


@dataclass
class Status:
    """One node's health for one period.

    Attributes
    ----------
    level : int
        OK, WARN or ERROR.
    message : str
        One line for a person.
    values : dict
        Name -> number or text (sent as text): totals and rates, with units in the names (``_s``, ``_per_s``).
    """

    level: int = OK
    message: str = ""
    values: dict = field(default_factory=dict)


def text(value) -> str:
    """A status value as diagnostic_msgs carries it (KeyValue.value is a string)."""
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.6g}"
    if isinstance(value, (list, tuple)):
        return ",".join(str(v) for v in value)
    return str(value)


def published_key(destination: int) -> str:
    """The status value in which a node counts the packets it published on its link to DER ``destination``
    (what an eavesdropper checks its recording against)."""
    return f"published_to_der{destination}"


class Changes:
    """What grew since the previous call: ``changes(counts)`` is ``counts`` minus the counts of the last call."""

    def __init__(self):
        self.previous: dict = {}

    def __call__(self, counts) -> dict:
        grown = {k: v - self.previous.get(k, 0) for k, v in counts.items() if v != self.previous.get(k, 0)}
        self.previous = dict(counts)
        return grown


class Diagnostics:
    """The once-a-second ``/diagnostics`` of one plan node.

    Parameters
    ----------
    node : PlanNode
        It provides ``status()`` (its own health), ``starting()`` (what it still waits for, or None) and
        ``final_values()`` (what only its final status says: the steps it published on each topic).
    publisher : rclpy.publisher.Publisher
        Of ``diagnostic_msgs/DiagnosticArray`` on the plan's diagnostics topic.
    period_s : float
        Seconds between statuses.

    Attributes
    ----------
    lateness_s : float
        How much later than due the latest tick ran (s). The EventsExecutor serves timers and messages in
        order of arrival, so for a node that falls behind its input this is how long a message waits.
    """

    def __init__(self, node, publisher, period_s: float = PERIOD_S):
        self.node, self.publisher, self.period_s = node, publisher, period_s
        self.started = time.monotonic()
        #: which run of the node a status comes from (a process killed and restarted is a new life of its nodes)
        self.life = str(time.time_ns())
        self.last_tick: float | None = None
        self.lateness_s = 0.0
        self.hardware_id = f"{node.plan.host_of(node.plan_name)}/{node.spec.process}"
        self.done = False  # after the final status: no more
        node.create_timer(period_s, self.tick)

    def tick(self) -> None:
        if self.done:
            return
        now = time.monotonic()
        if self.last_tick is not None:
            self.lateness_s = max(0.0, now - self.last_tick - self.period_s)
        self.last_tick = now
        self.publish()

    def current(self, final: bool = False) -> Status:
        """The node's status now, with what every node shares (readiness) applied."""
        status = self.node.status()
        waiting = self.node.starting()
        status.values = {"role": self.node.spec.role, "life": self.life, **status.values}
        if waiting is not None:
            waited = time.monotonic() - self.started
            status.values["ready"] = "false"
            status.message = f"not ready after {waited:.0f} s; {waiting}"
            if waited >= STARTUP_GRACE_S:
                status.level = max(status.level, WARN)
        if final:
            status.values.update(self.node.final_values())
            status.values["final"] = "true"
            status.message = f"final: {status.message}"
        return status

    def message(self, status: Status):
        """The DiagnosticArray of ``status``."""
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

        msg = DiagnosticArray()
        msg.header.stamp = self.node.get_clock().now().to_msg()
        msg.status = [DiagnosticStatus(level=bytes([status.level]), name=self.node.plan_name,
                                       message=status.message, hardware_id=self.hardware_id,
                                       values=[KeyValue(key=k, value=text(v)) for k, v in status.values.items()])]
        return msg

    def publish(self, final: bool = False) -> None:
        """Publish the node's status now (``final``: the last one, after the node finished its work; it is not
        waited for: a reliable writer's acknowledgement can take a heartbeat period, seconds, and the sample is
        on its way already)."""
        self.publisher.publish(self.message(self.current(final)))
        self.done = self.done or final


def level_of(status) -> int:
    """The level of a received ``DiagnosticStatus`` as an int (the field is a byte)."""
    level = status.level
    return level[0] if isinstance(level, (bytes, bytearray)) else int(level)
