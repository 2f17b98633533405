"""The run recorder: every topic the plan has it read, recorded into a rosbag2 bag directory.

It subscribes raw (the CDR bytes as published, never deserialized) and writes
them as rosbag2 does, a bag directory (``metadata.yaml`` and ``<name>_0.mcap``),
so ``ros2 bag``, Foxglove and ``rosbags`` open it. The bag is flushed every
``flush_period`` seconds: a killed recorder leaves a bag readable up to its
last flush; on SIGINT or SIGTERM it first records what is still queued
(``finish``), then closes the file cleanly. Subscriptions keep all samples
(``RECORDING`` QoS), so a recorder that falls behind catches up instead of
losing the oldest. When it closes its bag it checks it against what the writers
of its topics with steps (measurements, commands, plant states, ``/clock``)
list in their final ``/diagnostics`` statuses, over every file of the bag, and
writes what it lacks, and why, into the bag's ``qsdc_audit`` record
(:mod:`~qsdc_ros.ros.recording.audit`). The eavesdropper
(:mod:`.eavesdropper_node`) is a recorder of the channel links.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from rclpy.serialization import deserialize_message

from ...plan.model import STOP_STAGE, RunPlan
from ..live.live_view import LiveView
from ..recording.audit import DROPPED, STEP_KINDS, Audit, Held, Reports, audit, step_readers
from ..recording.bag_dir import BagWriter
from ..transport.message_types import message_class
from ..transport.qos import LOCKSTEP, qos_yaml
from ..transport.udp_sockets import dropped_datagrams
from .command import parse
from .diagnostics import ERROR, OK, WARN, Status
from .hosting import host
from .plan_node import PlanNode
from .runtime import spin_until_quiet


class RecorderNode(PlanNode):
    """Writes every topic the plan has ``name`` record to ``path``; announces ready once all are matched.

    With ``foxglove`` in its plan entry it also serves what it records live (:mod:`qsdc_ros.ros.live.live_view`).

    Parameters
    ----------
    context : rclpy.context.Context
    plan : RunPlan
    name : str
        The recorder's node in the plan (``recorder``; ``eavesdropper`` for an :class:`EavesdropperNode`).
    path : path-like
        The bag directory to write (a rosbag2 bag: ``metadata.yaml`` and ``<name>_0.mcap``).
    scenario : Scenario, optional
        The plan's scenario, already loaded.
    flush_period : float
        Seconds between flushes.
    resume : bool
        The recorder was restarted in its run: add the next file to the bag at ``path`` instead of replacing it.
    """

    def __init__(self, context, plan: RunPlan, name: str, path, scenario=None, flush_period: float = 1.0,
                 resume: bool = False):
        super().__init__(context, plan, name)
        self.scenario = scenario or plan.load_scenario()
        # the run's end is for the node's process (PlanNode hears it), not a topic of the recording
        self.recorded = sorted(plan.records(name), key=lambda t: t.name)
        #: what the writers said on /diagnostics (this recorder's, and what earlier files of its bag hold), what
        #: the bag holds of each topic with steps, and those topics with their writers: what its audit checks
        self.reports = Reports()
        self.checked = {t.name: t.writers for t in self.recorded if t.kind in STEP_KINDS}
        statuses = [t for t in self.recorded if t.kind == "diagnostics"]
        self._status_topic = statuses[0].name if statuses else None
        self._status_type = message_class(statuses[0].type) if statuses else None
        self.held = Held(step_readers({t.name: t.kind for t in self.recorded}, self.scenario.run_settings.dt),
                         also=self._statuses_in if statuses else None)
        self.audit_result: Audit | None = None
        self.writer = BagWriter(path, [(t.name, t.type) for t in self.recorded], qos_yaml(LOCKSTEP), self.metadata(),
                                resume=resume, held=self.held)
        self.subscriptions_by_topic = {
            t.name: self.subscription(t, lambda data, topic=t.name: self.on_data(topic, data), raw=True,
                                      keep_all=True) for t in self.recorded}
        # what draining on shutdown waits for: topics whose writers all stop before us (not /diagnostics, which
        # we and the other recorders write too), each with how many of its writers share our process (they
        # finished before we drain, but stay matched until the process ends)
        stage = STOP_STAGE[self.spec.role]
        ours = {n for p in plan.processes.values() if name in p.nodes for n in p.nodes}
        self.awaited = [(self.subscriptions_by_topic[t.name], len(ours.intersection(t.writers)))
                        for t in self.recorded if all(STOP_STAGE[plan.node(w).role] < stage for w in t.writers)
                        and not ours.issuperset(t.writers)]
        self._written_before = 0
        self.live = None
        if self.spec.foxglove:
            self.live = LiveView(self.spec.foxglove, [(t.name, t.type) for t in self.recorded])
            self.get_logger().info(f"live view on {self.live.url} (Foxglove: Open connection, Foxglove WebSocket)")
        self.last_data = time.monotonic()
        self.recorded_at_stop = 0
        self._drops_at_start = dropped_datagrams()
        self.create_timer(flush_period, self.writer.flush)
        self.create_timer(0.05, self.check_ready)

    @classmethod
    def from_plan(cls, context, plan: RunPlan, name: str, out_dir, scenario, resume: bool = False) -> RecorderNode:
        """The recorder ``name`` of ``plan``, writing its bag into the run's output folder ``out_dir`` (adding a
        file to it with ``resume``)."""
        if out_dir is None:
            raise ValueError(f"the {plan.node(name).role} needs an output folder (--out DIR)")
        file = plan.node(name).file
        if file is None:
            raise ValueError(f"the plan gives {name} no bag file")
        return cls(context, plan, name, Path(out_dir) / file, scenario, resume=resume)

    def _statuses_in(self, topic: str, data: bytes) -> None:
        """Keep the statuses of a /diagnostics message the bag holds (the writers' final ones list what they
        published)."""
        if topic == self._status_topic:
            try:
                msg = deserialize_message(data, self._status_type)
            except Exception:
                return
            self.take_statuses(msg)

    def take_statuses(self, msg) -> None:
        """The statuses of one ``DiagnosticArray``, into :attr:`reports`."""
        for status in msg.status:
            self.reports.take(status.name, {kv.key: kv.value for kv in status.values})

    def on_data(self, topic: str, data: bytes) -> None:
        """Write one raw message of ``topic`` (and serve it live)."""
        now = time.time_ns()
        self.writer.add(topic, data, now)
        self.last_data = time.monotonic()
        if self.live is not None:
            self.live.log(topic, data, now)

    def metadata(self) -> dict[str, object]:
        """What the file's ``qsdc_run`` record says about the run: enough for ``qsdc plot`` and ``qsdc attack``
        to rebuild the scenario (its YAML text is stored) and score against it; the writer stores each value as
        its str."""
        s, plan = self.scenario.run_settings, self.plan
        return {"scenario": self.scenario.name, "scenario_yaml": Path(self.scenario.source).read_text(),
                "controller": plan.controller, "seed": s.seed, "dt": s.dt, "t_end": s.t_end,
                "settings": json.dumps(plan.settings), "role": self.spec.role,
                "intercept_resend": str(self.spec.intercept_resend), "run_id": plan.run_id}

    #: record the backlog until no message came for 0.3 s, at most 60 s (a loaded 150-DER eavesdropper was still
    #: recording after 8 s); the launcher gives the recorders' stage more than that before SIGKILL
    QUIET_S, DRAIN_LIMIT_S = 0.3, 60.0

    def last_activity(self) -> float:
        return self.last_data

    def busy(self) -> bool:
        """A writer is still matched: it may still deliver (on another host, a DER finishing its last step).
        Writers that finish wait for our acknowledgements and then leave, so this ends."""
        return any(sub.get_publisher_count() > local for sub, local in self.awaited)

    #: seconds behind its input at which a recorder warns (WARN), and reports an ERROR
    BEHIND_S, BEHIND_ERROR_S = 1.0, 8.0

    def udp_drops(self) -> int | None:
        """Datagrams the kernel dropped on this process's UDP sockets since the recorder started (their receive
        buffers were full: the process fell behind); None where the kernel does not say (not Linux)."""
        now = dropped_datagrams()
        return None if now is None or self._drops_at_start is None else now - self._drops_at_start

    def status(self) -> Status:
        """Messages written and the backlog: WARN once ``BEHIND_S`` behind, ERROR once ``BEHIND_ERROR_S`` behind
        (the run outpaces the recorder for good). ``udp_drops`` counts the datagrams its process's sockets
        dropped (:meth:`udp_drops`)."""
        total = sum(self.writer.counts.values())
        diagnostics = self.diagnostics
        assert diagnostics is not None  # status() is what the diagnostics publish
        elapsed = diagnostics.period_s + diagnostics.lateness_s
        rate = (total - self._written_before) / elapsed
        self._written_before = total
        behind = diagnostics.lateness_s
        level = ERROR if behind >= self.BEHIND_ERROR_S else WARN if behind >= self.BEHIND_S else OK
        message = f"wrote {total} messages on {len(self.writer.counts)} topics ({rate:.0f}/s) to "
        message += str(self.writer.directory)
        if level != OK:
            message += f"; {behind:.1f} s behind its input"
        values = {"messages_written": total, "messages_per_s": rate, "topics": len(self.writer.counts),
                  "backlog_s": behind, "backlog_messages": round(behind * rate), "bag": str(self.writer.directory)}
        drops = self.udp_drops()
        if drops is not None:
            values["udp_drops"] = drops
        return Status(level, message, values)

    def finish(self, executor) -> None:
        """Record our own final status (published just now) before the bag is closed (then, as every node, the
        stage waits for the acknowledgements of what we sent: an intercepting eavesdropper's forwarded packets)."""
        spin_until_quiet(executor, self.last_activity, self.QUIET_S, 1.0)

    def report(self) -> None:
        total = sum(self.writer.counts.values())
        self.get_logger().info(f"recorded {total} messages on {len(self.writer.counts)} topics"
                               + (f", {total - self.recorded_at_stop} of them while shutting down"
                                  if total > self.recorded_at_stop else "") + self._drops_phrase())

    def _drops_phrase(self) -> str:
        """``"; its process's UDP sockets dropped N datagrams ..."`` when they dropped any, else ``""``."""
        drops = self.udp_drops()
        if not drops:
            return ""
        return (f"; its process's UDP sockets dropped {drops} datagrams (receive buffers full: the process fell "
                f"behind; see receiveBufferSize in the Fast DDS profile and net.core.rmem_max)")

    def stopping(self) -> None:
        """The stop signal came: what is recorded from now on was queued."""
        self.recorded_at_stop = sum(self.writer.counts.values())

    def audit(self) -> dict[str, str]:
        """What the bag (every file of it, this one about to close cleanly) lacks of what its writers' final
        statuses list, and why, for its ``qsdc_audit`` record (:meth:`~qsdc_ros.ros.recording.audit.Audit.record`;
        with ``udp_drops`` where the kernel says: datagrams its process's sockets dropped, see
        :mod:`~qsdc_ros.ros.transport.udp_sockets`); the result is kept in :attr:`audit_result`."""
        self.held.end_life(closed=True)
        self.audit_result = audit(self.held, self.reports, self.checked)
        record = self.audit_result.record()
        drops = self.udp_drops()
        if drops is not None:
            record["udp_drops"] = str(drops)
        return record

    def close(self) -> None:
        """Finish the MCAP file (summary and footer, and the audit of what it lacks) and the bag's metadata; stop
        serving the live view."""
        record = self.audit()
        result = self.audit_result
        assert result is not None  # audit() sets it
        if result.count(DROPPED):
            self.get_logger().error(f"the recording lacks messages its writers published: {result.summary()}: "
                                    + "; ".join(result.lines(most=4)[:20]) + self._drops_phrase())
        elif result.lost:
            self.get_logger().warning(f"the recording lacks messages its writers published: {result.summary()}: "
                                      + "; ".join(result.lines(most=4)[:20]))
        else:
            self.get_logger().info(f"audit of {self.writer.directory}: {result.summary()}")
        self.writer.close(record)
        if self.live is not None:
            self.live.close()


def main(argv: list[str] | None = None) -> int:
    """``qsdc_recorder`` (``qsdc recorder``, ``ros2 run qsdc_ros qsdc_recorder``): the run recorder of a run plan
    in this process, recording into ``--out DIR``; the exit status."""
    return host(parse("recorder", argv), {"recorder": RecorderNode})
