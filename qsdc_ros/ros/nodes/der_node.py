"""One DER as a ROS 2 node: its controller and quantum register, on the topics its run plan gives it.

Per lockstep step k: on the plant's measurement k the DER sends its twin pair
(or, for DAPI, its classical value) on one topic per directed link to each
neighbour the plant listed, waits for theirs, runs the core controller and
publishes its command (with its telemetry). Everything that arrives on a link is
validated; a malformed packet is logged with its reason and counted, never
used. A neighbour that stays silent for the plan's ``neighbour_timeout`` is
left out of that step, so a killed DER cannot stall the others. The
controller is built from the first connected measurement (at step 0 that is
the steady state the in-process engine starts from), so a DER never builds
the plant. With ``link_keys = bb84`` (the keyed controller) the DER first runs
the BB84 exchanges of its links over the plan's exchange topics
(:mod:`.der_keys`), once its topics are matched and before it announces ready:
the controller is built with their final keys.

Several DER nodes may share a process and an executor; each keeps its own
controller, register and random stream.
"""

from __future__ import annotations

import json
import math
import time
from collections import Counter, defaultdict
from typing import Any

from std_msgs.msg import String

from ...control.registry import build_controller, controller_kind
from ...control.signals import Command, Measurement
from ...otp import OtpLinkKeys, WegmanCarterTags, otp_link_keys
from ...plan.model import NodeSpec, RunPlan
from ...security.keystore import Keystore
from ...security.link_keys import LinkKeys
from ..recording.audit import StepRanges, steps_key
from ..transport import codec, wire
from .command import parse
from .der_keys import DerKeys
from .diagnostics import ERROR, OK, WARN, Changes, Status, published_key
from .hosting import host
from .plan_node import PlanNode

#: how far ahead of the current step a packet may be before it is refused (steps)
MAX_LEAD_STEPS = 1000
#: rejection reasons that mean someone is injecting packets (only with a keystore): an ERROR on /diagnostics
AUTHENTICATION_REASONS = ("bad_tag", "missing_tag", "no_key")
#: a flood of bad packets is counted in full but logged at most once per this period (s) per topic and reason:
#: one log call costs ~1.5 ms in rclpy (it reads the caller's source line), more than handling the packet
REJECTION_LOG_PERIOD_S = 5.0
#: while not ready, what the DER waits for is logged once per this period (s)
WAITING_LOG_PERIOD_S = 10.0


def _der_id(spec: NodeSpec) -> int:
    if spec.der_id is None:
        raise ValueError(f"node {spec.name} of the plan has no DER id")
    return spec.der_id


class DerNode(PlanNode):
    """A DER of a run plan: subscribes to its measurement and incoming links, publishes its links, command
    (with its telemetry).

    Parameters
    ----------
    context : rclpy.context.Context
    plan : RunPlan
    name : str
        The DER's node in the plan (``der<i>``).
    scenario : Scenario, optional
        The plan's scenario, already loaded (processes hosting several DERs load it once).
    """

    def __init__(self, context, plan: RunPlan, name: str, scenario=None, out_dir=None):
        super().__init__(context, plan, name)
        self.der_id = _der_id(self.spec)
        self.scenario = scenario or plan.load_scenario()
        if self.der_id not in self.scenario.der_ids:
            raise ValueError(f"unknown DER id {self.der_id} in {self.scenario.name}; the DERs are "
                             f"{self.scenario.der_ids}")
        self.controller_name = plan.controller
        self.kind = controller_kind(plan.controller)
        self.link_codec = codec.LINK_CODECS.get(self.kind.link)
        self.controller: Any = None  # built at the first connected measurement (build_controller)
        self.dt = self.scenario.run_settings.dt
        self.neighbour_timeout = plan.lockstep.neighbour_timeout
        self.keystore: Keystore | None = None
        self.link_keys: LinkKeys | OtpLinkKeys | None = None
        self.keys: DerKeys | None = None
        self.kme: Any = None  # the SAE of a key manager (key_source = etsi014: .der_kme.DerKme)
        #: what signs and checks the packet tags: the keystore's keys, or the BB84 keys
        self.tag_keys: Keystore | WegmanCarterTags | None = None
        bb84 = self._set_up_keys(plan, name, out_dir)
        self.alarms_reported = 0

        # state of the lockstep
        self.measurement: Measurement | None = None
        self.measurement_since = 0.0
        self.links_sent = False  # the current measurement's packets are out (a key manager's keys may hold them)
        self.answered_step = -1
        self.inbox: dict[int, dict[int, object]] = defaultdict(dict)
        self.rejected: Counter[str] = Counter()  # by reason
        self._rejection_lines: dict[tuple[str, str], tuple[float, int]] = {}  # (topic, reason) -> (logged, held)
        self.last_packet = 0.0  # time.monotonic() of the latest link callback
        self.published: Counter[int] = Counter()
        self.early_measurement: bytes | None = None
        self.missed: Counter[int] = Counter()  # neighbour id -> steps taken without its packet
        self.new_rejections, self.new_misses, self.new_starved = Changes(), Changes(), Changes()

        self.link_pubs: dict[int, Any] = {}  # destination -> its rclpy publisher
        self.link_subs: dict[int, Any] = {}  # source -> its rclpy subscription
        self.link_topics: dict[int, str] = {}
        self.plug_pub: Any = None  # the plug notes to the plant (a microgrid plant, lifecycle services)
        self.unplugged = False  # deactivated mid-run: off the grid until activated
        #: topic -> the steps this DER published on it (its links and its command), for its final status
        self.sent_steps: dict[str, StepRanges] = {}
        self.link_steps: dict[int, StepRanges] = {}  # destination -> its link topic's entry of sent_steps
        for topic in plan.writes(name):
            if topic.kind == "command":
                self.command_pub = self.publisher(topic)
                self.command_steps = self.sent_steps[topic.name] = StepRanges()
            elif topic.kind == "alarm":
                self.alarm_pub = self.publisher(topic)
            elif topic.kind == "plug":
                self.plug_pub = self.publisher(topic)
            elif topic.kind == "link":
                assert topic.link is not None  # a link topic names its link
                self.link_pubs[topic.link.destination] = self.publisher(topic)
                self.link_steps[topic.link.destination] = self.sent_steps[topic.name] = StepRanges()
        for topic in plan.reads(name):
            if topic.kind == "measurement":
                self.subscription(topic, self.on_measurement, raw=True, newest=True)
            elif topic.kind == "link":
                assert topic.link is not None
                j = topic.link.source
                self.link_topics[j] = topic.name
                # raw: we deserialize ourselves, so bytes that are not a packet are a counted rejection
                self.link_subs[j] = self.subscription(topic, lambda data, j=j: self.on_link_bytes(j, data), raw=True)
        self.graph_neighbours = sorted(self.link_pubs)
        if bb84:  # the keystore (if any) authenticates the exchanges, whose final keys then key the links
            self.keys = DerKeys(self, plan, name, self.scenario, self.keystore)
        self.started = self._said_waiting = time.monotonic()
        self.last_measurement: float | None = None  # time.monotonic() of the latest measurement from the plant
        self.first_step: int | None = None  # the first step this node answered (a restarted DER rejoins there)
        self.create_timer(0.05, self.on_timer)
        self.get_logger().info(f"DER {self.der_id} of {self.scenario.name} up ({self.controller_name}, "
                               f"neighbours {self.graph_neighbours})")

    def _set_up_keys(self, plan: RunPlan, name: str, out_dir) -> bool:
        """The link keys and tag keys of the controller (one-time-pad pools, filled by a key manager with
        ``key_source = etsi014``; or a keystore's); True when BB84 exchanges make them before the run."""
        s = self.scenario.run_settings
        bb84 = self.kind.keyed and s.link_keys == "bb84"
        if self.kind.keyed and s.key_mode == "otp":  # the pools key the links and their tags, keystore or not
            self.link_keys = otp_link_keys(self.scenario, self.der_id)
            self.tag_keys = self.link_keys.tag_keystore()
            if s.key_source == "etsi014":
                from .der_kme import DerKme  # aiohttp: ~0.3 s to import, for this key source only
                self.kme = DerKme(self, plan, name, self.scenario, self.link_keys, out_dir)
        elif plan.keystore:
            self.keystore = self.tag_keys = Keystore.load(plan.keystore)
            if self.kind.keyed and not bb84:  # the keystore's link secrets key the links too
                self.link_keys = LinkKeys.from_keystore(self.keystore)
        return bb84

    @classmethod
    def from_plan(cls, context, plan: RunPlan, name: str, out_dir, scenario, resume: bool = False) -> DerNode:
        return cls(context, plan, name, scenario=scenario, out_dir=out_dir)

    # --- readiness ------------------------------------------------------------
    def prepared(self) -> bool:
        """The BB84 exchanges (``link_keys = bb84``), once the topics are matched: True once they have ended and
        the link keys are set."""
        if self.kme is not None and not self.kme.poll():
            return False
        if self.keys is None:
            return True
        if not self.keys.poll():
            return False
        keys = self.keys.link_keys
        assert keys is not None  # poll() is True once they are set
        self.link_keys = keys
        if self.keystore is not None:  # with authentication on, the packet tags are keyed by the BB84 keys too
            self.tag_keys = keys.tag_keystore()
        return True

    def starting(self) -> str | None:
        if not self.ready and self.kme is not None and not self.unmatched():
            return self.kme.starting()
        if not self.ready and self.keys is not None and not self.unmatched():
            return self.keys.starting()
        return super().starting()

    def on_ready(self) -> None:
        if self.early_measurement is not None:  # it came before we were ready: answer it now
            self.on_measurement(self.early_measurement)

    def last_activity(self) -> float:
        return self.last_packet

    def on_timer(self) -> None:
        if not self.check_ready() or self.last_measurement is None:
            self._say_waiting()
        if self.ready and self.keys is not None:
            self.keys.poll()  # exchanges again with a neighbour that restarted
        if self.kme is not None:
            self.kme.drain()  # what the KME answered since
            if self.measurement is not None and not self.links_sent:
                self.resume()  # the wait for keys on the way may be over
            self._say_waiting_for_keys()
        if self.measurement is not None and self.links_sent and \
                time.monotonic() - self.measurement_since > self.neighbour_timeout:
            missing = [j for j in self.measurement.neighbors if j not in self.inbox[self.measurement.step]]
            self.missed.update(missing)
            self.get_logger().warning(f"step {self.measurement.step}: no packet from DER(s) {missing} within "
                                      f"{self.neighbour_timeout:g} s; stepping without them")
            m = self.measurement
            self.measurement = Measurement(m.step, m.t, m.der_id, m.connected,
                                           tuple(j for j in m.neighbors if j not in missing), m.sharing_signal,
                                           m.droop_gain, m.output, m.local_value, m.mixing_purity)
            self.try_step()

    def _say_waiting_for_keys(self) -> None:
        """Log, every :data:`WAITING_LOG_PERIOD_S` s, what a step held back by its key batches waits for."""
        m, now = self.measurement, time.monotonic()
        if m is None or now - self.measurement_since < WAITING_LOG_PERIOD_S / 5 or \
                now - self._said_waiting < WAITING_LOG_PERIOD_S / 5:
            return
        waiting = self.kme.waiting_for(m.step) if self.links_sent else "keys on the way for its own links"
        if waiting:
            self._said_waiting = now
            self.get_logger().warning(f"step {m.step} waits {now - self.measurement_since:.1f} s for {waiting}")

    def _say_waiting(self) -> None:
        """Log what the node still waits for, every :data:`WAITING_LOG_PERIOD_S` s until it is ready and the
        plant's first measurement came (a DER restarted into a running lockstep that never rejoins says why)."""
        now = time.monotonic()
        if now - self._said_waiting >= WAITING_LOG_PERIOD_S:
            self._said_waiting = now
            waiting = self.starting() or "ready; no measurement from the plant yet"
            self.get_logger().info(f"not answering after {now - self.started:.0f} s: {waiting}")

    # --- inputs -----------------------------------------------------------------
    def reject(self, topic: str, reason: str, detail: str) -> None:
        """Count a refused packet; log it unless the same topic and reason was logged less than
        :data:`REJECTION_LOG_PERIOD_S` ago (the next line then says how many were not logged)."""
        self.rejected[reason] += 1
        now = time.monotonic()
        logged, held = self._rejection_lines.get((topic, reason), (-math.inf, 0))
        if now - logged < REJECTION_LOG_PERIOD_S:
            self._rejection_lines[topic, reason] = (logged, held + 1)
            return
        self._rejection_lines[topic, reason] = (now, 0)
        unlogged = f"; {held} more like it since the last line" if held else ""
        self.get_logger().warning(f"rejected packet on {topic}: {reason}: {detail} "
                                  f"(rejected so far: {sum(self.rejected.values())}{unlogged})")

    @property
    def _codec(self) -> codec.LinkCodec:
        """The packet codec of the controller's links (a controller with links is the only one with link topics)."""
        if self.link_codec is None:
            raise ValueError(f"controller {self.controller_name} has no links")
        return self.link_codec

    def on_link_bytes(self, source: int, data: bytes) -> None:
        """A packet as it came off the wire; undecodable bytes are rejected, never raised."""
        self.last_packet = time.monotonic()
        try:
            msg = self._codec.read(data)
        except wire.WireError as exc:
            self.reject(self.link_topics[source], "undecodable", str(exc))
            return
        self.on_link(source, msg)

    def on_link(self, source: int, msg) -> None:
        """A decoded packet (a message, or its fields as :mod:`wire` reads them) from DER ``source``."""
        topic = self.link_topics[source]
        if self.kme is not None and self.kme.pending(int(msg.step), source):
            self.kme.hold(source, msg)  # its tag's pad is drawn once the step's key batch is agreed
            return
        if getattr(self.tag_keys, "per_step", False) and int(msg.step) > self.answered_step + MAX_LEAD_STEPS:
            # before the tag: checking it would draw the pool's keys up to that step
            self.reject(topic, "future_step", f"step {msg.step} is too far ahead of {self.answered_step + 1}")
            return
        try:
            if self.tag_keys is not None:
                codec.check_tag(msg, self.tag_keys, source, self.der_id)
            payload = self._codec.check(msg, source, self.der_id)
        except codec.PacketRejected as exc:
            self.reject(topic, exc.reason, str(exc))
            return
        step = int(msg.step)
        if step <= self.answered_step:
            self.reject(topic, "stale_step", f"step {step} is already done (now at {self.answered_step + 1})")
            return
        if step > self.answered_step + MAX_LEAD_STEPS:
            self.reject(topic, "future_step", f"step {step} is too far ahead of {self.answered_step + 1}")
            return
        if source in self.inbox[step]:
            self.reject(topic, "duplicate", f"a second packet from DER {source} for step {step}")
            return
        self.inbox[step][source] = payload
        self.try_step()

    def on_measurement(self, data: bytes) -> None:
        self.last_measurement = time.monotonic()
        if not self.ready:
            self.early_measurement = data  # links not matched yet: what we sent could be lost; answer once ready
            return
        self.early_measurement = None
        try:
            m = wire.decode_measurement(data)
        except wire.WireError as exc:
            self.get_logger().warning(f"undecodable measurement ignored: {exc}")
            return
        if m.der_id != self.der_id:
            self.get_logger().warning(f"measurement for DER {m.der_id} on DER {self.der_id}'s topic ignored")
            return
        if m.step <= self.answered_step:
            return  # already answered (a late duplicate)
        if not m.connected:
            if not self.unplugged:  # unplugged by the scenario: a heartbeat; by its lifecycle: the plant waits for none
                self._answer(Command(m.step, self.der_id, math.nan, math.nan), m.t, None)
            return
        if self.controller is None:
            self.controller = build_controller(self.scenario, self.controller_name, self.der_id, m, self.link_keys)
        self.measurement, self.measurement_since = m, time.monotonic()
        self.links_sent = False
        self.resume()

    def resume(self) -> None:
        """Send the current step's packets unless the key manager's keys for them are still on the way, then step
        if every input is in (called again when they come, and by the timer)."""
        m = self.measurement
        if m is None:
            return
        if not self.links_sent:
            if self.kme is not None and self.kme.holds_back(m.step):
                return
            if self.link_codec is not None:
                self._send_links(m)
            self.links_sent = True
        self.try_step()

    # --- lifecycle ----------------------------------------------------------------
    def leave(self) -> str | None:
        """Deactivated mid-run: tell the plant, which unplugs this DER from the grid at its next step (as a
        plug-and-play ``disconnect`` event); the steps already measured are still answered, then none."""
        if self.plug_pub is None:
            return ("the plant cannot unplug a DER: " + ("a phase scenario has no grid" if self.scenario.model not in
                                                          ("ac", "dc") else "the plan has no lifecycle services"))
        self.unplugged = True
        self._plug(False)
        return None

    def rejoin(self) -> str | None:
        """Activated after :meth:`leave`: ask the plant to plug this DER in again at its next step."""
        self.unplugged = False
        self._plug(True)
        return None

    def _plug(self, plugged: bool) -> None:
        self.plug_pub.publish(String(data=json.dumps({"der": self.der_id, "plugged": plugged,
                                                      "after_step": self.answered_step})))
        self.get_logger().info(f"{'activated: asks to rejoin' if plugged else 'deactivated: leaves'} the grid after "
                               f"step {self.answered_step}")

    def _send_links(self, m: Measurement) -> None:
        link, me = self._codec, self.der_id
        prepared: dict[int, Any] = {}  # a payload shared by several links is packed once; only the destination differs
        for j in m.neighbors:
            pub = self.link_pubs.get(j)
            payload = self.controller.outgoing(m.step, j)
            if pub is None or payload is None:  # None: a keyed link without a key sends nothing
                continue
            parts = prepared.get(id(payload))
            if parts is None:
                parts = prepared[id(payload)] = link.prepare(payload)
            tag = b"" if self.tag_keys is None else codec.tag_of(link.fields(parts, me, j, m.step, m.t),
                                                                 self.tag_keys)
            pub.publish(link.encode(parts, me, j, m.step, m.t, tag))
            self.published[j] += 1
            self.link_steps[j].add(m.step)

    def report(self) -> None:
        """Log what was published per link and what was rejected, by reason (read by tests and users)."""
        for j, count in sorted(self.published.items()):
            self.get_logger().info(f"published {count} packets on {self.link_pubs[j].topic_name}")
        self.get_logger().info(f"rejected {sum(self.rejected.values())} packets: {dict(self.rejected)}")
        pools = self.link_keys if isinstance(self.link_keys, OtpLinkKeys) else None
        digests = pools.digests(self.answered_step) if pools is not None else {}
        for (i, j), (bits, digest) in digests.items():
            assert pools is not None  # digests come from pools
            starved = pools.streams[i, j].starved  # the streams of these digests
            self.get_logger().info(f"key pool {i}>{j}: {bits} bits taken through step {self.answered_step}, "
                                   f"ledger {digest}; starved steps: {StepRanges.of(starved).text() or 'none'}")
        if self.kme is not None:
            self.kme.report()

    def close(self) -> None:
        if self.kme is not None:
            self.kme.stop()

    def status(self) -> Status:
        """Steps answered, neighbours missed and packets rejected (by reason); WARN for a rejection or a missed
        neighbour in the last period, ERROR for a packet that failed authentication."""
        rejected, missed = self.new_rejections(self.rejected), self.new_misses(self.missed)
        starved = self.new_starved(getattr(self.controller, "starved_steps", {}))
        total = sum(self.rejected.values())
        level, parts = OK, [f"answered {self.answered_step + 1} steps"]
        if missed:
            level = WARN
            parts.append("stepped without DER(s) " + ", ".join(f"{j} ({n}x)" for j, n in sorted(missed.items())))
        if starved:
            level = WARN
            parts.append("key pool short: left out DER(s) " + ", ".join(f"{j} ({n}x)" for j, n in
                                                                       sorted(starved.items())))
        if rejected:
            level = ERROR if any(r in rejected for r in AUTHENTICATION_REASONS) else max(level, WARN)
            parts.append(f"rejected {sum(rejected.values())} packets (" +
                         ", ".join(f"{r} {n}" for r, n in sorted(rejected.items())) + ")")
        elif total:
            parts.append(f"{total} packets rejected earlier")
        values = {"steps_answered": self.answered_step + 1, "neighbours": self.graph_neighbours,
                  "neighbours_missing": sorted(missed), "neighbour_steps_missed": sum(self.missed.values()),
                  "packets_published": sum(self.published.values()),
                  **{published_key(j): n for j, n in sorted(self.published.items())}, "rejected_packets": total,
                  **{f"rejected_{r}": n for r, n in sorted(self.rejected.items())},
                  **{f"starved_from_der{j}": n for j, n in getattr(self.controller, "starved_steps", {}).items()},
                  **(self.kme.values() if self.kme is not None else {})}
        return Status(level, "; ".join(parts), values)

    def final_values(self) -> dict[str, str]:
        """The steps published on each link and on the command topic (what the recorders check their bags
        against)."""
        return {steps_key(topic): steps.text() for topic, steps in self.sent_steps.items()}

    # --- the step -----------------------------------------------------------------
    def try_step(self) -> None:
        m = self.measurement
        if m is None or not self.links_sent:
            return
        if self.kme is not None and self.kme.pending(m.step):
            return  # a key batch of this step is not agreed yet: its confirmation steps the DER
        received = self.inbox.get(m.step, {})
        # a keyed link refused, alarmed or (otp) starved at this step: not waited for
        listens = getattr(self.controller, "listens_to", None)
        if any(j not in received and (listens is None or listens(j, m.step)) for j in m.neighbors):
            return
        command = self.controller.update(m, {j: received[j] for j in m.neighbors if j in received}, self.dt)
        self._report_alarms()
        self._answer(command, m.t, self.controller.telemetry)

    def _report_alarms(self) -> None:
        """Log and publish the eavesdropping alarms the last step raised (the plant puts them in the summary)."""
        alarms = getattr(self.controller, "alarms", ())
        for alarm in alarms[self.alarms_reported:]:
            self.get_logger().error(f"eavesdropper alarm on link {alarm.link} at t = {alarm.t:.2f} s "
                                    f"({alarm.failures} of {alarm.checks} checked copies failed); no longer "
                                    f"using the link")
            self.alarm_pub.publish(String(data=json.dumps(alarm.as_dict())))
        self.alarms_reported = len(alarms)

    def _answer(self, command: Command, t: float, telemetry) -> None:
        self.command_pub.publish(wire.encode_command(command, t, telemetry, sum(self.rejected.values())))
        self.command_steps.add(command.step)
        if self.first_step is None:
            self.first_step = command.step
            self.get_logger().info(f"answered the plant from step {command.step}")
        self.answered_step = command.step
        self.measurement = None
        if self.kme is not None:
            self.kme.after_step()
        for step in [s for s in self.inbox if s <= command.step]:
            del self.inbox[step]


def main(argv: list[str] | None = None) -> int:
    """``qsdc_der`` (``qsdc der``, ``ros2 run qsdc_ros qsdc_der``): one DER of a run plan in this process, until
    the run is done or SIGINT/SIGTERM; the exit status. ``qsdc_der --help`` lists the options."""
    return host(parse("der", argv), {"der": DerNode})
