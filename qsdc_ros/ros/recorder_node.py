"""Recording topics: the eavesdropper (channel links) and the run recorder (everything else).

Both subscribe raw (the CDR bytes as published, never deserialized) and write
them as rosbag2 does, a bag directory (``metadata.yaml`` and ``<name>_0.mcap``),
so ``ros2 bag``, Foxglove and ``rosbags`` open them. The bag is
flushed every ``flush_period`` seconds: a killed recorder leaves a bag
readable up to its last flush; on SIGINT or SIGTERM it first records what is
still queued (``finish``), then closes the file cleanly. Subscriptions keep
all samples (``RECORDING`` QoS), so a recorder that falls behind catches up
instead of losing the oldest.
"""

from __future__ import annotations

import json
import struct
import time
from pathlib import Path

from ..plan.model import STOP_STAGE, RunPlan
from .bag_dir import BagWriter
from .diagnostics import ERROR, OK, WARN, Status
from .plan_node import PlanNode
from .qos import LOCKSTEP, qos_yaml


#: the step of a channel or classical packet in its CDR bytes (after the 4-byte header and the 8-byte stamp)
STEP = struct.Struct("<Q")


def missing_packets(links, reported: dict, counts: dict) -> tuple[dict[str, int], list[str]]:
    """Check a recording of link topics against what their writers said they published.

    Parameters
    ----------
    links : list of TopicSpec
        The recorded link topics (each with its writer nodes and its link).
    reported : dict
        Writer node -> the values of its latest /diagnostics status (``final`` "true" on its last one).
    counts : dict
        Topic -> messages recorded.

    Returns
    -------
    missing : dict
        Topic -> messages published but not recorded (only topics that lack some).
    unverified : list of str
        Topics with a writer that sent no final status with its count (a killed process): not checked.
    """
    from .diagnostics import published_key

    missing, unverified = {}, []
    for topic in links:
        key = published_key(topic.link.destination)
        finals = [reported.get(w, {}) for w in topic.writers]
        if not all(f.get("final") == "true" and key in f for f in finals):
            unverified.append(topic.name)
            continue
        short = sum(int(f[key]) for f in finals) - counts.get(topic.name, 0)
        if short > 0:
            missing[topic.name] = short
    return missing, sorted(unverified)


class RecorderNode(PlanNode):
    """Writes every topic the plan has ``name`` read to ``path``; announces ready once all are matched.

    An eavesdropper is a recorder whose topics are the tapped links; with ``intercept_resend`` in its plan
    entry it also forwards a collapsed copy of each packet on the topic its receiver reads instead, and, with
    BB84 link keys, each qubit of the attacked links' exchanges measured in a random basis and resent as found
    (:class:`~qsdc_ros.eve.intercept_resend.Bb84InterceptResend`, as ``qsdc keys --intercept-resend``). With
    ``foxglove`` in its plan entry a recorder also serves what it records live (:mod:`.live_view`).

    Parameters
    ----------
    context : rclpy.context.Context
    plan : RunPlan
    name : str
        The recorder's node in the plan (``eavesdropper`` or ``recorder``).
    path : path-like
        The bag directory to write (a rosbag2 bag: ``metadata.yaml`` and ``<name>_0.mcap``).
    scenario : Scenario, optional
        The plan's scenario, already loaded.
    flush_period : float
        Seconds between flushes.
    """

    def __init__(self, context, plan: RunPlan, name: str, path, scenario=None, flush_period: float = 1.0):
        super().__init__(context, plan, name)
        from .process import plan_scenario

        self.scenario = scenario or plan_scenario(plan)
        # the run's end is for the node's process (PlanNode hears it), not a topic of the recording; the
        # eavesdropper reads /diagnostics only to check her recording against what each writer says it sent
        self.auditing = self.spec.role == "eavesdropper"
        wanted = sorted(plan.records(name), key=lambda t: t.name)
        self.reported: dict[str, dict[str, str]] = {}  # writer node -> its latest status values
        self.steps: dict[str, tuple[int, int]] = {}  # link topic -> the first and last step recorded
        for t in plan.reads(name):
            if self.auditing and t.kind == "diagnostics":
                from diagnostic_msgs.msg import DiagnosticArray

                self.subscription(t, self.on_status, msg_type=DiagnosticArray)
        self.writer = BagWriter(path, [(t.name, t.type) for t in wanted], qos_yaml(LOCKSTEP), self.metadata())
        self.subscriptions_by_topic = {
            t.name: self.subscription(t, lambda data, topic=t.name: self.on_data(topic, data), raw=True,
                                      keep_all=True) for t in wanted}
        # what draining on shutdown waits for: topics whose writers all stop before us (not /diagnostics, which
        # we and the other recorders write too), each with how many of its writers share our process (they
        # finished before we drain, but stay matched until the process ends)
        stage = STOP_STAGE[self.spec.role]
        ours = {n for p in plan.processes.values() if name in p.nodes for n in p.nodes}
        self.awaited = [(self.subscriptions_by_topic[t.name], len(ours.intersection(t.writers))) for t in wanted
                        if all(STOP_STAGE[plan.node(w).role] < stage for w in t.writers)
                        and not ours.issuperset(t.writers)]
        self._written_before = 0
        self.interceptor, self.forward_pubs = None, {}
        self.held: list[tuple[str, bytes]] = []  # what came to forward before her publishers had their readers
        self.live = None
        if self.spec.foxglove:
            from .live_view import LiveView

            self.live = LiveView(self.spec.foxglove, [(t.name, t.type) for t in wanted])
            self.get_logger().info(f"live view on {self.live.url} (Foxglove: Open connection, Foxglove WebSocket)")
        if self.spec.intercept_resend:
            self._enable_intercept_resend(plan, wanted)
        self.last_data = time.monotonic()
        self.recorded_at_stop = 0
        self.create_timer(flush_period, self.writer.flush)
        self.create_timer(0.05, self.check_ready)

    def on_data(self, topic: str, data: bytes) -> None:
        """Write one raw message of ``topic``; with intercept-resend also forward Eve's collapsed copy."""
        now = time.time_ns()
        self.writer.add(topic, data, now)
        if self.auditing and len(data) >= 20:  # the step of a link packet (CDR: header, stamp, then the step)
            step = STEP.unpack_from(data, 12)[0]
            first, last = self.steps.get(topic, (step, step))
            self.steps[topic] = (min(first, step), max(last, step))
        self.last_data = time.monotonic()
        if self.live is not None:
            self.live.log(topic, data, now)
        if topic in self.forward_pubs:
            if self.ready:
                self.forward(topic, data)
            else:  # a BB84 exchange may start before she is ready; its receiver would miss what she sent now
                self.held.append((topic, data))

    def on_status(self, msg) -> None:
        """A node's status: keep its counts, the final one over any earlier one."""
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if self.reported.get(status.name, {}).get("final") != "true":
                self.reported[status.name] = values

    def audit(self) -> dict[str, str]:
        """What the recording lacks of what its writers said they published: ``missing`` (JSON, topic ->
        messages) and ``unverified`` (JSON, the topics whose writers sent no final status: a killed process)."""
        links = [t for t in self.plan.reads(self.plan_name) if t.kind == "link" and t.name in self.writer.counts]
        missing, unverified = missing_packets(links, self.reported, self.writer.counts)
        steps = {t: list(self.steps[t]) for t in missing if t in self.steps}  # what she has of those: first, last
        return {"missing": json.dumps(missing, sort_keys=True), "unverified": json.dumps(unverified),
                "recorded_steps": json.dumps(steps, sort_keys=True)}

    def on_ready(self) -> None:
        """Forward what she held back while her publishers were not matched yet."""
        held, self.held = self.held, []
        for topic, data in held:
            self.forward(topic, data)

    def _enable_intercept_resend(self, plan: RunPlan, tapped) -> None:
        """Measure every tapped copy (and BB84 qubit) once and forward what she found on the topic of the same
        link and kind that the plan has this node write."""
        from qsdc_msgs.msg import ChannelPacket
        from qsdc_msgs.msg import QubitBatch as QubitBatchMsg

        from ..eve.intercept_resend import ATTACKERS, Bb84InterceptResend

        spec = self.spec
        links = {(link.source, link.destination) for link in spec.links} or None
        seed = self.scenario.settings["seed"]
        self.interceptor = ATTACKERS[spec.attacker or "measure"](links, seed=seed, fraction=spec.fraction)
        self.exchange_interceptor = Bb84InterceptResend(links, seed=seed)
        types = {"link": ChannelPacket, "bb84_qubits": QubitBatchMsg}
        out = {(t.kind, t.link): t for t in plan.writes(self.plan_name) if t.kind in types}
        self.forward_kinds = {}
        for t in tapped:  # the classical exchange messages she only reads (their tags stop her changing them)
            target = out.get((t.kind, t.link))
            if target is not None:
                self.forward_kinds[t.name] = t.kind
                self.forward_pubs[t.name] = self.publisher(target, types[t.kind])

    def metadata(self) -> dict[str, str]:
        """What the file's ``qsdc_run`` record says about the run: enough for ``qsdc plot`` and ``qsdc attack``
        to rebuild the scenario (its YAML text is stored) and score against it."""
        s, plan = self.scenario.settings, self.plan
        return {"scenario": self.scenario.name, "scenario_yaml": Path(self.scenario.source).read_text(),
                "controller": plan.controller, "seed": s["seed"], "dt": s["dt"], "t_end": s["t_end"],
                "settings": json.dumps(plan.settings), "role": self.spec.role,
                "intercept_resend": str(self.spec.intercept_resend), "run_id": plan.run_id}

    def forward(self, topic: str, data: bytes) -> None:
        """Measure a tapped packet's twins (or a BB84 batch's qubits) and publish what she found on the
        intercepted topic; what she cannot read goes on unchanged."""
        if self.forward_kinds[topic] == "bb84_qubits":
            self._forward_qubits(topic, data)
            return
        from qsdc_msgs.msg import ChannelPacket
        from rclpy.serialization import deserialize_message

        from . import codec

        try:
            msg = deserialize_message(data, ChannelPacket)
            pair = codec.decode_channel_packet(msg)
        except Exception:  # noqa: BLE001 - Eve forwards what she cannot read unchanged
            self.forward_pubs[topic].publish(data)
            return
        out = self.interceptor(int(msg.step), int(msg.source_der), int(msg.destination_der), pair)
        if out is pair:  # not taken: forwarded as it came (its tag, if any, intact)
            self.forward_pubs[topic].publish(data)
            return
        self.forward_pubs[topic].publish(codec.encode_channel_packet(out, msg.source_der, msg.destination_der,
                                                                     msg.step, codec.seconds_of(msg.stamp)))

    def _forward_qubits(self, topic: str, data: bytes) -> None:
        from . import bb84_codec
        from ..security.der_exchange import ExchangeRejected

        try:
            batch = bb84_codec.read_batch(data)
        except ExchangeRejected:
            self.forward_pubs[topic].publish(data)
            return
        out = self.exchange_interceptor(batch)
        self.forward_pubs[topic].publish(data if out is batch else bb84_codec.encode_batch(out))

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

    def status(self) -> Status:
        """Messages written and the backlog: WARN once ``BEHIND_S`` behind, ERROR once ``BEHIND_ERROR_S`` behind
        (the run outpaces the recorder for good)."""
        total = sum(self.writer.counts.values())
        elapsed = self.diagnostics.period_s + self.diagnostics.lateness_s
        rate = (total - self._written_before) / elapsed
        self._written_before = total
        behind = self.diagnostics.lateness_s
        level = ERROR if behind >= self.BEHIND_ERROR_S else WARN if behind >= self.BEHIND_S else OK
        message = f"wrote {total} messages on {len(self.writer.counts)} topics ({rate:.0f}/s) to "
        message += str(self.writer.directory)
        if level != OK:
            message += f"; {behind:.1f} s behind its input"
        return Status(level, message, {"messages_written": total, "messages_per_s": rate,
                                       "topics": len(self.writer.counts), "backlog_s": behind,
                                       "backlog_messages": round(behind * rate), "bag": str(self.writer.directory)})

    def finish(self, executor) -> None:
        """Record our own final status (published just now) before the bag is closed (then, as every node, the
        stage waits for the acknowledgements of what we sent: an intercepting eavesdropper's forwarded packets)."""
        from .node_main import spin_until_quiet

        spin_until_quiet(executor, self.last_activity, self.QUIET_S, 1.0)

    def report(self) -> None:
        total = sum(self.writer.counts.values())
        self.get_logger().info(f"recorded {total} messages on {len(self.writer.counts)} topics"
                               + (f", {total - self.recorded_at_stop} of them while shutting down"
                                  if total > self.recorded_at_stop else ""))

    def stopping(self) -> None:
        """The stop signal came: what is recorded from now on was queued."""
        self.recorded_at_stop = sum(self.writer.counts.values())

    def close(self) -> None:
        """Finish the MCAP file (summary and footer, and for the eavesdropper the audit of what it lacks) and
        the bag's metadata; stop serving the live view."""
        audit = self.audit() if self.auditing else None
        if audit is not None and audit["missing"] != "{}":
            self.get_logger().error(f"the recording lacks packets its writers published: {audit['missing']} "
                                    f"(recorded steps, first and last: {audit['recorded_steps']})")
        self.writer.close(audit)
        if self.live is not None:
            self.live.close()
