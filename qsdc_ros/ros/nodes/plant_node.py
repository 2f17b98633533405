"""The plant as a ROS 2 node: it owns the plant model and the scenario's events, and paces the lockstep.

Per step k it publishes the measurements of step k to every DER, waits for the
step-k command of every DER it counts as answering, then advances the model.
A DER silent for ``timeout`` seconds counts as disconnected from then on
(plug-and-play, never a deadlock) until it answers again. It publishes
``/clock`` and one trajectory row per step on ``/qsdc/plant/state``, and at
the end writes the same output folder as the in-process engine. With BB84
link keys it also waits, before the first step, for both ends' outcome of every
link's exchange: a refused link becomes a note of the run (as in process) and
the outcomes its ``keys.json``.
"""

from __future__ import annotations

import json
import time
from collections import Counter
from typing import Any

from std_msgs.msg import String

from ...control.registry import controller_kind
from ...control.signals import Command
from ...engine.factory import build_plant, check_controller
from ...engine.result import RunResult, TelemetryLog
from ...grid.microgrid import MicrogridPlant
from ...otp import scenario_pools
from ...plan.model import RunPlan
from ...plan.run_end import RunEnd
from ...schema.events import Connection
from ...security.key_exchange import refused_line, settle
from ..recording.audit import StepRanges, steps_key
from ..transport import wire
from .command import parse
from .diagnostics import ERROR, OK, WARN, Status
from .hosting import host
from .plan_node import PlanNode
from .runtime import spin_until

#: of each kind of unreadable input (a command, an alarm, a BB84 outcome), this many are noted in full in the
#: run's warnings and log; the rest are counted, and the count is noted once at the end
NOTED_REJECTIONS = 3


class PlantNode(PlanNode):
    """The plant of a run plan: it waits until every node the plan lists announced ready and every topic of
    its own has the endpoints the plan gives it, then steps the scenario.

    Parameters
    ----------
    context : rclpy.context.Context
    plan : RunPlan
    name : str
        The plant's node in the plan.
    scenario : Scenario, optional
        The plan's scenario, already loaded.
    """

    def __init__(self, context, plan: RunPlan, name: str = "plant", scenario=None):
        super().__init__(context, plan, name)
        self.scenario = scenario or plan.load_scenario()
        self.controller = plan.controller
        check_controller(self.scenario, self.controller)
        self.timeout, self.startup_timeout = plan.lockstep.timeout, plan.lockstep.startup_timeout
        self.realtime = plan.lockstep.realtime
        self.plant = build_plant(self.scenario, self.controller)
        self.ids = list(self.plant.ids)
        planned = sorted(plan.ders())
        if planned != sorted(self.ids):
            raise ValueError(f"the plan's DERs {planned} are not the scenario's {self.ids}")
        self.expect = {plan.ready_token(n) for n in plan.announcers()}
        self.measurement_pubs: dict[int, Any] = {}  # DER -> rclpy publisher
        #: topic -> the steps published on it (measurements, states, clock), for the final status
        self.sent_steps: dict[str, StepRanges] = {}
        self.measurement_steps: dict[int, StepRanges] = {}  # DER -> its measurement topic's entry of sent_steps
        for topic in plan.writes(name):
            if topic.kind == "measurement":
                assert topic.der is not None  # a measurement topic is a DER's
                self.measurement_pubs[topic.der] = self.publisher(topic)
                self.measurement_steps[topic.der] = self.sent_steps[topic.name] = StepRanges()
            elif topic.kind == "clock":
                self.clock_pub = self.publisher(topic)
                self.clock_steps = self.sent_steps[topic.name] = StepRanges()
            elif topic.kind == "state":
                self.state_pub = self.publisher(topic)
                self.state_steps = self.sent_steps[topic.name] = StepRanges()
            elif topic.kind == "run_end":
                self.run_end_pub = self.publisher(topic)
        callbacks = {"command": (self.on_command, True), "ready": (self.on_announcement, False),
                     "alarm": (self.on_alarm, False), "bb84_result": (self.on_key_result, False),
                     "plug": (self.on_plug, False)}
        for topic in plan.reads(name):
            callback, raw = callbacks[topic.kind]
            self.subscription(topic, callback, raw=raw)
        self.announced: set[str] = set()
        self.commands: dict[int, Command] = {}
        self.pending: set[int] = set()  # DERs the step still waits for
        self.step = -1
        self.answering = {i: True for i in self.ids}
        self.counted_out: dict[int, int] = {}  # DER -> the step it last failed to answer
        self.plugs: list[tuple[int, bool]] = []  # (DER, plugged) notes of DERs' lifecycles, for the next step
        self.unplugged: set[int] = set()  # DERs their lifecycle took off the grid: not waited for
        self.paused = False  # deactivated mid-run: the lockstep waits before its next step
        self.telemetry = TelemetryLog(self.ids)
        self.notes: list[str] = []
        self.rejected: Counter[str] = Counter()  # kind of unreadable input -> how many were ignored
        self.names = self.plant.column_names()
        self.end: RunEnd | None = None  # once announced
        self.alarms: list[tuple] = []  # (step, der, arrival, alarm): in the in-process engine's order once sorted
        self.state_encoder = wire.PlantStateEncoder(self.names)
        #: links with a BB84 exchange ("i>j", in link order), each end's outcome of it, and the settled keys.json
        exchanged = {t.link for t in plan.topics.values() if t.kind == "bb84_qubits" and t.link is not None}
        self.exchanged = [str(link) for link in sorted(exchanged, key=lambda k: (k.source, k.destination))]
        self.key_ends: dict[tuple[str, str], dict] = {}
        self.key_exchange: dict | None = None
        self._last_look = (time.monotonic(), 0)  # (when, steps done) at the last status: the step rate

    def by_host(self, names) -> str:
        """``host B: der1, der2; host C: der9`` (node names grouped by the host the plan puts them on)."""
        hosts: dict[str, list[str]] = {}
        for name in names:
            hosts.setdefault(self.plan.host_of(name), []).append(name)
        return "; ".join(f"host {h}: {', '.join(n)}" for h, n in hosts.items())

    def missing(self, label: str = "never ready") -> str:
        """What the plant still waits for before the first step: nodes by host, then unmatched topics."""
        silent = [t.split("@")[0] for t in sorted(self.expect - self.announced)]
        parts = ([f"{label}: {self.by_host(silent)}"] if silent else []) + self.unmatched()
        unsettled = [link for link in self.exchanged if not self._settled(link)]
        if unsettled:
            parts.append(f"BB84 outcomes of link(s) {', '.join(unsettled)}")
        return "; ".join(parts)

    def announce_end(self, status: str, detail: str, lost=()) -> None:
        """Tell every host how the run ended (transient local: a host that joins late still reads it)."""
        self.end = end = RunEnd(self.plan.run_id, status, detail, tuple(lost))
        self.run_end_pub.publish(String(data=end.dumps()))

    def starting(self) -> str | None:
        """What the plant still waits for before the first step (None once it steps)."""
        return None if self.step >= 0 or self.end is not None else (self.missing("waiting for") or "about to step")

    def status(self) -> Status:
        """Steps per second and real-time factor over the last period, DERs not answering: WARN while any DER
        is counted as disconnected for not answering, ERROR when none answers."""
        now = time.monotonic()
        done = self.step + 1 if self.end is not None and self.end.status == "complete" else max(self.step, 0)
        then, before = self._last_look
        self._last_look = (now, done)
        rate = (done - before) / max(now - then, 1e-9)
        rtf = rate * self.scenario.run_settings.dt
        lost = [i for i in self.ids if not self.answering[i]]
        total = self.scenario.n_steps
        level = ERROR if len(lost) == len(self.ids) else WARN if lost else OK
        if self.end is not None:
            head = f"run {self.end.status}: {self.end.detail}"
        else:
            head = f"{done} of {total} steps done: {rate:.0f} steps/s (real-time factor {rtf:.2f})"
        message = head + (f"; not answering: DER(s) {', '.join(map(str, lost))}" if lost else "")
        return Status(level, message, {"steps_done": done, "steps": total, "steps_per_s": rate,
                                       "real_time_factor": rtf, "ders": len(self.ids),
                                       "ders_not_answering": lost,
                                       **{f"rejected_{k.replace(' ', '_').lower()}s": n
                                          for k, n in sorted(self.rejected.items())}})

    def all_ready(self) -> bool:
        """Every expected node announced ready and every publisher of ours has its readers."""
        return self.expect <= self.announced and not self.unmatched() and all(map(self._settled, self.exchanged))

    def _settled(self, link: str) -> bool:
        return (link, "sender") in self.key_ends and (link, "receiver") in self.key_ends

    def on_key_result(self, msg: String) -> None:
        """A DER's outcomes of its BB84 exchanges (JSON, as ``DerKeyExchange.report``), kept for ``keys.json``."""
        try:
            report = json.loads(msg.data)
            for link, entry in report["links"].items():
                if link not in self.exchanged or entry["end"] not in ("sender", "receiver") \
                        or not isinstance(entry["status"], str):
                    raise ValueError(f"no exchange {entry.get('end')!r} end of link {link!r} in this run")
                self.key_ends[link, entry["end"]] = dict(entry)
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            self._reject("BB84 outcome", exc)

    def _settle_keys(self) -> None:
        """Both ends' outcomes -> the run's keys.json, and a note for each refused link (in link order)."""
        if not self.exchanged:
            return
        links = {link: settle(self.key_ends[link, "sender"], self.key_ends[link, "receiver"])
                 for link in self.exchanged}
        self.key_exchange = {"links": links}
        for link, entry in links.items():
            if entry["status"] != "ok":
                self._note(refused_line(link, entry.get("reason", "")))

    def on_announcement(self, msg: String) -> None:
        self.announced.add(msg.data)

    def on_alarm(self, msg: String) -> None:
        """A DER's eavesdropping alarm (JSON, as ``Alarm.as_dict``), kept for the summary."""
        try:
            alarm = json.loads(msg.data)
            step = int(alarm["step"])
            alarm["t"] = step * self.scenario.run_settings.dt  # the step's time as the plant computes it (the stamp
            self.alarms.append((step, int(alarm["der"]), len(self.alarms), alarm))  # rounds it to ns)
        except (ValueError, KeyError, TypeError) as exc:
            self._reject("alarm", exc)

    def on_plug(self, msg: String) -> None:
        """A DER's lifecycle note (JSON ``{"der", "plugged", "after_step"}``): it leaves or rejoins the grid from
        the plant's next step."""
        try:
            note = json.loads(msg.data)
            der, plugged = int(note["der"]), note["plugged"]
            if der not in self.answering or not isinstance(plugged, bool):
                raise ValueError(f"no DER {der} in this run" if der not in self.answering else
                                 f"plugged is true or false, got {plugged!r}")
        except (ValueError, KeyError, TypeError) as exc:
            self._reject("plug note", exc)
            return
        self.plugs.append((der, plugged))

    def _apply_plugs(self, step: int) -> None:
        """The DERs' lifecycle notes since the last step, as the grid's disconnect/reconnect events at ``step``."""
        for der, plugged in self.plugs:
            if plugged == (der not in self.unplugged):
                continue  # as it is already
            assert isinstance(self.plant, MicrogridPlant)  # plug notes come from a microgrid's DERs only
            self.plant.events.add(Connection(step * self.scenario.run_settings.dt, der, plugged))
            (self.unplugged.discard if plugged else self.unplugged.add)(der)
            self._note(f"DER {der} {'rejoins' if plugged else 'leaves'} the grid at step {step} "
                       f"({'activated' if plugged else 'deactivated'} by its lifecycle)")
        self.plugs.clear()

    def leave(self) -> str | None:
        """Deactivated mid-run: the lockstep pauses before its next step (:meth:`rejoin` resumes it)."""
        self.paused = True
        self.get_logger().info(f"deactivated: the lockstep pauses before step {self.step + 1}")
        return None

    def rejoin(self) -> str | None:
        self.paused = False
        self.get_logger().info(f"activated: the lockstep resumes at step {self.step + 1}")
        return None

    def on_command(self, data: bytes) -> None:
        try:
            command, telemetry = wire.decode_report(data)
        except wire.WireError as exc:
            self._reject("command", exc)
            return
        self.telemetry.add(telemetry)
        der = command.der_id
        if der not in self.answering:
            return
        # a DER counted out is back when it answers a measurement sent after that (it reads only the newest
        # measurement, so what it answers is recent): it rejoins from the next step. Its answer may be to a
        # step already done: with nobody left to wait for, the plant moves on every dt
        if not self.answering[der] and command.step > self.counted_out.get(der, -1):
            self.answering[der] = True
            self._note(f"DER {der} answers again at step {self.step}; it rejoins")
        if command.step != self.step:  # only the step in progress takes a command
            return
        self.commands[der] = command
        self.pending.discard(der)

    def _note(self, text: str) -> None:
        self.notes.append(text)
        self.get_logger().warning(text)

    def _reject(self, kind: str, exc: Exception) -> None:
        """Count an unreadable input of ``kind``; the first :data:`NOTED_REJECTIONS` of a kind are noted in full (a
        flood of them neither fills the run's warnings nor the log)."""
        self.rejected[kind] += 1
        if self.rejected[kind] <= NOTED_REJECTIONS:
            self._note(f"unreadable {kind} ignored: {exc}")

    def _note_rejections(self) -> None:
        """At the end: how many unreadable inputs of each kind were ignored, where more than were noted."""
        for kind, n in sorted(self.rejected.items()):
            if n > NOTED_REJECTIONS:
                self._note(f"{n} unreadable {kind}s ignored in all (the first {NOTED_REJECTIONS} are noted above)")

    def _publish_state(self, step: int) -> None:
        row = self.plant.last_row()
        self.state_pub.publish(self.state_encoder.encode(step, row[0], row))
        self.state_steps.add(step)

    def final_values(self) -> dict[str, str]:
        """The steps published on every measurement topic, the plant state and the clock (what the run recorder
        checks its bag against)."""
        return {steps_key(topic): steps.text() for topic, steps in self.sent_steps.items()}

    def run(self, executor, stop, progress=None) -> RunResult | None:
        """Wait for every expected node, then step the scenario to its end.

        Returns the run's result; if a stop signal comes first, the result of the steps done so far (with a
        warning saying where it stopped), or None when it came before the first step.
        """
        if not spin_until(executor, self.all_ready, self.startup_timeout, stop):
            if not stop.stopped:
                problem = f"not ready after {self.startup_timeout:g} s: {self.missing()}"
                self.announce_end("failed", problem)
                raise TimeoutError(problem)
            self.announce_end("stopped", "stopped before the first step")
            return None
        self._settle_keys()
        n_steps, dt = self.scenario.n_steps, self.scenario.run_settings.dt
        started = time.perf_counter()
        self._publish_state(0)
        for step in range(n_steps):
            if self.paused:
                spin_until(executor, lambda: not self.paused, None, stop)
            self.step, self.commands = step, {}
            if self.plugs:
                self._apply_plugs(step)
            measurements = self.plant.measurements(step)
            t = step * dt
            self.clock_pub.publish(wire.encode_clock(t))
            self.clock_steps.add(step)
            for i, m in measurements.items():
                self.measurement_pubs[i].publish(wire.encode_measurement(m))
                self.measurement_steps[i].add(step)
            waiting = [i for i in self.ids if self.answering[i] and i not in self.unplugged]
            self.pending = set(waiting)  # on_command takes each DER out as it answers: an O(1) test per callback
            spin_until(executor, lambda: not self.pending, self.timeout, stop, slice_s=0.02)
            if stop.stopped:
                self._note(f"stopped at step {step} of {n_steps} (t = {step * dt:g} s): the outputs hold the steps "
                           f"done so far")
                break
            for i in waiting:
                if i not in self.commands:
                    self.answering[i], self.counted_out[i] = False, step
                    self._note(f"DER {i} did not answer step {step} within {self.timeout:g} s; "
                               f"it counts as disconnected")
            if isinstance(self.plant, MicrogridPlant):  # the plant that models availability
                for i in self.ids:
                    if bool(self.plant.available[self.plant.index[i]]) != self.answering[i]:
                        self.plant.set_available(i, self.answering[i])
            live = {i: c for i, c in self.commands.items() if measurements[i].connected}
            self.plant.advance(step, live)
            self._publish_state(step + 1)
            if progress:
                progress(step + 1, n_steps)
            if self.realtime:
                lag = started + (step + 1) * dt - time.perf_counter()
                if lag > 0:
                    spin_until(executor, lambda: False, lag, stop)
        wall = time.perf_counter() - started
        self._note_rejections()
        lost = [self.plan.ders()[i] for i in self.ids if not self.answering[i]]
        if lost:
            self._note(f"not answering at the end: {self.by_host(lost)}")
        if stop.stopped:
            self.announce_end("stopped", f"stopped at step {self.step} of {n_steps}", lost)
        else:
            self.announce_end("complete", f"{n_steps} steps", lost)
            spin_until(executor, lambda: False, 0.2, stop)  # let the last commands' echoes settle
        pools = scenario_pools(self.scenario) if controller_kind(self.controller).keyed and \
            self.scenario.run_settings.key_mode == "otp" else {}
        return RunResult(self.scenario, "ros", self.controller, self.plant.columns(), self.telemetry.columns(),
                         alarms=[a for *_, a in sorted(self.alarms, key=lambda a: a[:3])],
                         wall_s=wall, warnings=self.notes, events=self.plant.fired_events(),
                         key_exchange=self.key_exchange, **pools)


def main(argv: list[str] | None = None) -> int:
    """``qsdc_plant`` (``qsdc plant``, ``ros2 run qsdc_ros qsdc_plant``): the plant of a run plan in this process;
    it runs the lockstep and writes the run's outputs into ``--out DIR``; the exit status."""
    return host(parse("plant", argv), {"plant": PlantNode})
