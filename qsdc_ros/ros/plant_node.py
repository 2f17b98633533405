"""The plant as a ROS 2 node: it owns the plant model and the scenario's events, and paces the lockstep.

Per step k it publishes the measurements of step k to every DER, waits for the
step-k command of every DER it counts as answering, then advances the model.
A DER silent for ``timeout`` seconds counts as disconnected from then on
(plug-and-play, never a deadlock) until it answers again. It publishes
``/clock`` and one trajectory row per step on ``/qsdc/plant/state``, and at
the end writes the same output folder as the in-process engine.
"""

from __future__ import annotations

import sys
import time

from qsdc_msgs.msg import Command as CommandMsg
from qsdc_msgs.msg import Measurement as MeasurementMsg
from qsdc_msgs.msg import PlantState
from qsdc_msgs.msg import Telemetry as TelemetryMsg
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from ..control.signals import Measurement
from ..engine.factory import build_plant, check_controller
from ..engine.result import RunResult, TelemetryLog
from ..scenario.loader import load_scenario
from . import codec, topics
from ..scenario.loader import parse_assignments as parse_settings
from .isolation import ready_token
from .node_main import LIGHT_NODE, spin_until, unmatched
from .qos import LATCHED, LOCKSTEP


class PlantNode(Node):
    """ROS parameters: ``scenario``, ``controller``, ``settings`` (KEY=VALUE array), ``timeout`` (s, 2.0),
    ``startup_timeout`` (s, 120), ``realtime`` (bool), ``expect`` (names that must announce ready:
    default every DER), ``out`` (output folder, empty for none), ``recorded`` (bool: wait until the run
    recorder is matched to every publisher before the first step)."""

    def __init__(self, context, parameter_overrides=None):
        super().__init__("qsdc_plant", context=context, parameter_overrides=parameter_overrides or [], **LIGHT_NODE)
        for name, default in (("scenario", ""), ("controller", ""), ("settings", [""]), ("timeout", 2.0),
                              ("startup_timeout", 120.0), ("realtime", False), ("expect", [""]), ("out", ""),
                              ("skeleton", False), ("recorded", False)):
            self.declare_parameter(name, default)
        value = lambda n: self.get_parameter(n).value  # noqa: E731
        self.scenario = load_scenario(value("scenario"), parse_settings([s for s in value("settings") if s]))
        self.controller = value("controller") or self.scenario.controllers[0]
        check_controller(self.scenario, self.controller)
        self.timeout, self.startup_timeout = float(value("timeout")), float(value("startup_timeout"))
        self.realtime, self.out = bool(value("realtime")), value("out")
        self.skeleton = bool(value("skeleton"))  # same messages, no plant computation (benchmark floor)
        self.plant = build_plant(self.scenario, self.controller)
        self.ids = list(self.plant.ids)
        self.expect = {ready_token(s) for s in value("expect") if s} or {ready_token(f"der{i}") for i in self.ids}
        self.measurement_pubs = {i: self.create_publisher(MeasurementMsg, topics.measurement_topic(i), LOCKSTEP)
                                 for i in self.ids}
        self.clock_pub = self.create_publisher(Clock, topics.CLOCK, LOCKSTEP)
        self.state_pub = self.create_publisher(PlantState, topics.PLANT_STATE, LOCKSTEP)
        recorded = int(bool(value("recorded")))
        self.expected_readers = [(self.clock_pub, recorded), (self.state_pub, recorded)] + [
            (pub, 1 + recorded) for pub in self.measurement_pubs.values()]
        # the DERs' writers must be matched on our side too: a reader drops data of an undiscovered writer
        self.expected_writers = []
        for i in self.ids:
            self.expected_writers += [
                (self.create_subscription(CommandMsg, topics.command_topic(i), self.on_command, LOCKSTEP), 1),
                (self.create_subscription(TelemetryMsg, topics.telemetry_topic(i), self.on_telemetry, LOCKSTEP), 1)]
        self.create_subscription(String, topics.READY, self.on_ready, LATCHED)
        self.ready: set[str] = set()
        self.commands: dict[int, object] = {}
        self.step = -1
        self.answering = {i: True for i in self.ids}
        self.telemetry = TelemetryLog(self.ids)
        self.notes: list[str] = []
        self.names = self.plant.column_names()

    def all_ready(self) -> bool:
        """Every expected node announced ready and every publisher of ours has its readers."""
        return self.expect <= self.ready and not unmatched(self.expected_readers, self.expected_writers)

    def on_ready(self, msg: String) -> None:
        self.ready.add(msg.data)

    def on_command(self, msg: CommandMsg) -> None:
        der = int(msg.der_id)
        if der not in self.answering:
            return
        if not self.answering[der]:
            self.answering[der] = True  # it answers again: rejoins from the next step
            self._note(f"DER {der} answers again at step {self.step}; it rejoins")
        if int(msg.step) == self.step:
            self.commands[der] = codec.decode_command(msg)

    def on_telemetry(self, msg: TelemetryMsg) -> None:
        self.telemetry.add(codec.decode_telemetry(msg))

    def _note(self, text: str) -> None:
        self.notes.append(text)
        self.get_logger().warning(text)

    def _publish_state(self, step: int) -> None:
        row = self.plant.rows[-1]
        msg = PlantState(stamp=codec.stamp_of(row[0]), step=step, names=self.names, values=[float(v) for v in row])
        self.state_pub.publish(msg)

    def run(self, executor, stop, progress=None) -> RunResult | None:
        """Wait for every expected node, then step the scenario to its end; None if stopped."""
        if not spin_until(executor, self.all_ready, self.startup_timeout, stop):
            if not stop.stopped:
                missing = sorted(self.expect - self.ready) + unmatched(self.expected_readers, self.expected_writers)
                raise TimeoutError(f"not ready after {self.startup_timeout:g} s: {', '.join(missing)}")
            return None
        n_steps, dt = self.scenario.n_steps, self.scenario.settings["dt"]
        started = time.perf_counter()
        self._publish_state(0)
        for step in range(n_steps):
            self.step, self.commands = step, {}
            if self.skeleton:
                if step == 0:
                    first = self.plant.measurements(0)
                measurements = {i: Measurement(step, step * dt, i, True, m.neighbors, m.sharing_signal, m.droop_gain,
                                               m.output, m.local_value) for i, m in first.items()}
            else:
                measurements = self.plant.measurements(step)
            t = step * dt
            self.clock_pub.publish(Clock(clock=codec.stamp_of(t)))
            for i, m in measurements.items():
                self.measurement_pubs[i].publish(codec.encode_measurement(m))
            waiting = [i for i in self.ids if self.answering[i]]
            spin_until(executor, lambda: all(i in self.commands for i in waiting), self.timeout, stop, slice_s=0.02)
            if stop.stopped:
                return None
            for i in waiting:
                if i not in self.commands:
                    self.answering[i] = False
                    self._note(f"DER {i} did not answer step {step} within {self.timeout:g} s; "
                               f"it counts as disconnected")
            if hasattr(self.plant, "set_available"):
                for i in self.ids:
                    if bool(self.plant.available[self.plant.index[i]]) != self.answering[i]:
                        self.plant.set_available(i, self.answering[i])
            live = {i: c for i, c in self.commands.items() if measurements[i].connected}
            if not self.skeleton:
                self.plant.advance(step, live)
            self._publish_state(step + 1)
            if progress:
                progress(step + 1, n_steps)
            if self.realtime:
                lag = started + (step + 1) * dt - time.perf_counter()
                if lag > 0:
                    spin_until(executor, lambda: False, lag, stop)
        wall = time.perf_counter() - started
        # let the last telemetry arrive
        spin_until(executor, lambda: False, 0.2, stop)
        if self.skeleton:
            return "skeleton"
        return RunResult(self.scenario, "ros", self.controller, self.plant.columns(), self.telemetry.columns(),
                         wall_s=wall, warnings=self.notes, events=self.plant.fired_events())


def print_progress(done: int, total: int) -> None:
    """Progress lines on stdout for the launcher: ``progress DONE TOTAL``."""
    if done == total or done % max(1, total // 50) == 0:
        print(f"progress {done} {total}", flush=True)
        sys.stdout.flush()
