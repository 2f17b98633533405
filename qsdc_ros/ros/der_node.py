"""One DER as a ROS 2 node: its controller and quantum register, on topics.

Per lockstep step k: on the plant's measurement k the DER sends its twin pair
(or, for DAPI, its classical value) on one topic per directed link to each
neighbour the plant listed, waits for theirs, runs the core controller and
publishes its command and telemetry. Everything that arrives on a link is
validated; a malformed packet is logged with its reason and counted, never
used. A neighbour that stays silent for ``neighbour_timeout`` seconds is left
out of that step, so a killed DER cannot stall the others.

Run it as ``qsdc der --scenario ac-step-load --der-id 3 [--controller qsdc]``,
or with ROS parameters: ``qsdc der --ros-args -p scenario:=ac-step-load -p
der_id:=3`` or ``--ros-args --params-file der3.yaml``.
"""

from __future__ import annotations

import math
import time
from collections import Counter, defaultdict

from qsdc_msgs.msg import ChannelPacket, ClassicalPacket, Measurement as MeasurementMsg
from qsdc_msgs.msg import Command as CommandMsg
from qsdc_msgs.msg import Telemetry as TelemetryMsg
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from std_msgs.msg import String

from ..control.signals import Command, Measurement
from ..engine.factory import build_controller, build_plant, check_controller, communication_edges
from ..scenario.graph import neighbours, parse_links
from ..scenario.loader import load_scenario
from ..scenario.loader import parse_assignments as parse_settings
from . import codec, topics
from .isolation import ready_token
from .node_main import LIGHT_NODE, spin_until_quiet, unmatched, wait_for_acks
from .qos import LATCHED, LOCKSTEP

#: how far ahead of the current step a packet may be before it is refused (steps)
MAX_LEAD_STEPS = 1000


class DerNode(Node):
    """A DER: subscribes to its measurement and incoming links, publishes its links, command and telemetry.

    ROS parameters: ``scenario`` (name or .yaml path), ``der_id`` (1-based),
    ``controller`` (qsdc, qdc, dapi, none; default the scenario's first),
    ``settings`` (string array of KEY=VALUE, as ``qsdc run --set``),
    ``neighbour_timeout`` (s, default 1.0), ``recorded`` (bool: a run recorder listens to the command
    and telemetry), ``tapped_links`` (links an eavesdropper listens to, "1-2,3>4" or "all"),
    ``attacked_links`` (links a forger publishes on and listens to). The DER announces ready only once
    every publisher is matched by every reader it expects and every subscription by every writer it
    expects: a DDS reader drops data from a writer it has not discovered yet, and the writer only
    resends after its next heartbeat, seconds later.
    """

    def __init__(self, context, parameter_overrides=None, name: str | None = None):
        super().__init__(name or "qsdc_der", context=context, parameter_overrides=parameter_overrides or [],
                         automatically_declare_parameters_from_overrides=False, **LIGHT_NODE)
        self.declare_parameter("scenario", "")
        self.declare_parameter("der_id", 0)
        self.declare_parameter("controller", "")
        self.declare_parameter("settings", [""])
        self.declare_parameter("neighbour_timeout", 1.0)
        self.declare_parameter("skeleton", False)
        self.declare_parameter("keystore", "")
        self.declare_parameter("listen_prefix", topics.CHANNEL_PREFIX)
        self.declare_parameter("recorded", False)
        self.declare_parameter("tapped_links", "")
        self.declare_parameter("attacked_links", "")
        scenario_name = self.get_parameter("scenario").value
        self.der_id = int(self.get_parameter("der_id").value)
        settings = [s for s in self.get_parameter("settings").value if s]
        self.neighbour_timeout = float(self.get_parameter("neighbour_timeout").value)
        # skeleton: the same topics and message pattern with no computation (the benchmark's floor)
        self.skeleton = bool(self.get_parameter("skeleton").value)
        keystore = self.get_parameter("keystore").value
        self.keystore = None
        if keystore:
            from ..security.keystore import Keystore

            self.keystore = Keystore.load(keystore)
        if not scenario_name:
            raise ValueError("the DER needs a scenario (parameter 'scenario' or --scenario)")
        self.scenario = load_scenario(scenario_name, parse_settings(settings))
        self.controller_name = self.get_parameter("controller").value or self.scenario.controllers[0]
        check_controller(self.scenario, self.controller_name)
        plant = build_plant(self.scenario, self.controller_name)  # for the initial steady state only
        if self.der_id not in plant.ids:
            raise ValueError(f"unknown DER id {self.der_id} in {self.scenario.name}; the DERs are {plant.ids}")
        self.controller = build_controller(self.scenario, self.controller_name, self.der_id, plant)
        self.dt = self.scenario.settings["dt"]
        self.graph_neighbours = neighbours(communication_edges(self.scenario), self.der_id)
        self.mode = {"qsdc": "quantum", "qdc": "quantum", "qsdc-keyed": "quantum",
                     "dapi": "classical"}.get(self.controller_name, "none")

        # state of the lockstep
        self.measurement: Measurement | None = None
        self.measurement_since = 0.0
        self.answered_step = -1
        self.inbox: dict[int, dict[int, object]] = defaultdict(dict)
        self.rejected = Counter()
        self.last_packet = 0.0  # time.monotonic() of the latest link callback
        self.published = Counter()

        self.command_pub = self.create_publisher(CommandMsg, topics.command_topic(self.der_id), LOCKSTEP)
        self.telemetry_pub = self.create_publisher(TelemetryMsg, topics.telemetry_topic(self.der_id), LOCKSTEP)
        self.ready_pub = self.create_publisher(String, topics.READY, LATCHED)
        self.measurement_sub = self.create_subscription(MeasurementMsg, topics.measurement_topic(self.der_id),
                                                        self.on_measurement, LOCKSTEP)
        self.link_pubs, self.link_subs = {}, {}
        if self.mode != "none":
            msg_type, topic = (ChannelPacket, topics.channel_topic) if self.mode == "quantum" else \
                (ClassicalPacket, topics.classical_topic)
            for j in self.graph_neighbours:
                self.link_pubs[j] = self.create_publisher(msg_type, topic(self.der_id, j), LOCKSTEP)
                # raw: we deserialize ourselves, so bytes that are not a packet are a counted rejection
                listen = topic(j, self.der_id)
                if self.mode == "quantum":  # an intercept-resend run moves the receiving ends
                    listen = topics.channel_topic(j, self.der_id, self.get_parameter("listen_prefix").value)
                self.link_subs[j] = self.create_subscription(
                    msg_type, listen, lambda data, j=j: self.on_link_bytes(j, data), LOCKSTEP, raw=True)
            self.link_type = msg_type
        self.expected_readers, self.expected_writers = self._expected_matches()
        self.ready = False
        self.early_measurement = None
        self.create_timer(0.05, self.on_timer)
        self.get_logger().info(f"DER {self.der_id} of {self.scenario.name} up ({self.controller_name}, "
                               f"neighbours {self.graph_neighbours})")

    # --- readiness ------------------------------------------------------------
    def _expected_matches(self) -> tuple[list[tuple[object, int]], list[tuple[object, int]]]:
        """(publisher, readers it must have) and (subscription, writers it must have) for the lockstep."""
        edges = communication_edges(self.scenario)
        links = lambda name: set(parse_links(self.get_parameter(name).value, edges) or ())  # noqa: E731
        tapped, attacked = links("tapped_links"), links("attacked_links")
        recorded = int(bool(self.get_parameter("recorded").value))
        # in an intercept-resend run the neighbour listens on the eavesdropper's forwarding topic instead
        neighbour_listens = int(self.get_parameter("listen_prefix").value == topics.CHANNEL_PREFIX)
        readers = [(self.command_pub, 1 + recorded), (self.telemetry_pub, 1 + recorded)]
        for j, pub in self.link_pubs.items():
            out = (self.der_id, j)
            readers.append((pub, max(1, neighbour_listens + int(out in tapped) + int(out in attacked))))
        writers = [(self.measurement_sub, 1)]
        for j, sub in self.link_subs.items():
            writers.append((sub, 1 + int((j, self.der_id) in attacked and neighbour_listens)))
        return readers, writers

    def _matched(self) -> bool:
        return not unmatched(self.expected_readers, self.expected_writers)

    def finish(self, executor, timeout_s: float = 1.0) -> None:
        """Before shutting down: handle the packets that already arrived (so the rejection counts are complete),
        then wait (at most ``timeout_s`` s) until every reader has acknowledged what we sent."""
        spin_until_quiet(executor, lambda: self.last_packet, quiet_s=0.2, limit_s=2.0)
        for topic in wait_for_acks([pub for pub, _ in self.expected_readers], timeout_s):
            self.get_logger().warning(f"not every reader acknowledged {topic} before shutdown")

    def on_timer(self) -> None:
        if not self.ready and self._matched():
            self.ready = True
            self.ready_pub.publish(String(data=ready_token(f"der{self.der_id}")))
            if self.early_measurement is not None:  # it came before we were ready: answer it now
                self.on_measurement(self.early_measurement)
        if self.measurement is not None and time.monotonic() - self.measurement_since > self.neighbour_timeout:
            missing = [j for j in self.measurement.neighbors if j not in self.inbox[self.measurement.step]]
            self.get_logger().warning(f"step {self.measurement.step}: no packet from DER(s) {missing} within "
                                      f"{self.neighbour_timeout:g} s; stepping without them")
            m = self.measurement
            self.measurement = Measurement(m.step, m.t, m.der_id, m.connected,
                                           tuple(j for j in m.neighbors if j not in missing), m.sharing_signal,
                                           m.droop_gain, m.output, m.local_value, m.mixing_purity)
            self.try_step()

    # --- inputs -----------------------------------------------------------------
    def reject(self, topic: str, reason: str, detail: str) -> None:
        self.rejected[reason] += 1
        self.get_logger().warning(f"rejected packet on {topic}: {reason}: {detail} "
                                  f"(rejected so far: {sum(self.rejected.values())})")

    def on_link_bytes(self, source: int, data: bytes) -> None:
        """A packet as it came off the wire; undecodable bytes are rejected, never raised."""
        self.last_packet = time.monotonic()
        try:
            msg = deserialize_message(data, self.link_type)
        except Exception as exc:  # rclpy raises RMWError (or others) for bytes that are not the type
            self.reject((topics.channel_topic if self.mode == "quantum" else topics.classical_topic)(
                source, self.der_id), "undecodable", f"{type(exc).__name__}: {exc}".strip())
            return
        self.on_link(source, msg)

    def on_link(self, source: int, msg) -> None:
        if self.skeleton:
            self.inbox[int(msg.step)][source] = msg
            self.try_step()
            return
        topic = (topics.channel_topic if self.mode == "quantum" else topics.classical_topic)(source, self.der_id)
        try:
            if self.keystore is not None:
                codec.check_tag(msg, self.keystore, source, self.der_id)
            if self.mode == "quantum":
                payload = codec.decode_channel_packet(msg, source, self.der_id)
            else:
                payload = codec.decode_classical_packet(msg, source, self.der_id)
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

    def on_measurement(self, msg) -> None:
        if not self.ready:
            self.early_measurement = msg  # links not matched yet: what we sent could be lost; answer once ready
            return
        self.early_measurement = None
        m = codec.decode_measurement(msg)
        if m.der_id != self.der_id:
            self.get_logger().warning(f"measurement for DER {m.der_id} on DER {self.der_id}'s topic ignored")
            return
        if m.step <= self.answered_step:
            return  # already answered (a late duplicate)
        if not m.connected:
            self._answer(Command(m.step, self.der_id, math.nan, math.nan), m.t, telemetry=False)
            return
        self.measurement, self.measurement_since = m, time.monotonic()
        if self.mode != "none":
            self._send_links(m)
        self.try_step()

    def _send_links(self, m: Measurement) -> None:
        payload = self.controller.outgoing(0 if self.skeleton else m.step)
        encode = codec.encode_channel_packet if self.mode == "quantum" else codec.encode_classical_packet
        msg = encode(payload, self.der_id, 0, m.step, m.t)  # one message; only the destination differs
        for j in m.neighbors:
            if j not in self.link_pubs:
                continue
            msg.destination_der = j
            if self.keystore is not None:
                codec.sign_packet(msg, self.keystore)
            self.link_pubs[j].publish(msg)  # serialized here, so reusing msg is safe
            self.published[j] += 1

    def report(self) -> None:
        """Log what was published per link and what was rejected, by reason (read by tests and users)."""
        make = topics.channel_topic if self.mode == "quantum" else topics.classical_topic
        for j, count in sorted(self.published.items()):
            self.get_logger().info(f"published {count} packets on {make(self.der_id, j)}")
        self.get_logger().info(f"rejected {sum(self.rejected.values())} packets: {dict(self.rejected)}")

    # --- the step -----------------------------------------------------------------
    def try_step(self) -> None:
        m = self.measurement
        if m is None:
            return
        received = self.inbox.get(m.step, {})
        if any(j not in received for j in m.neighbors):
            return
        if self.skeleton:
            if self.controller.telemetry is None:  # one real step, reused: same message sizes, no computation
                self._skeleton_command = self.controller.update(
                    Measurement(0, 0.0, self.der_id, True, (), m.sharing_signal), {}, self.dt)
            c = self._skeleton_command
            self._answer(Command(m.step, self.der_id, c.secondary, c.phase), m.t, telemetry=True)
            return
        command = self.controller.update(m, {j: received[j] for j in m.neighbors}, self.dt)
        self._answer(command, m.t, telemetry=True)

    def _answer(self, command: Command, t: float, telemetry: bool) -> None:
        self.command_pub.publish(codec.encode_command(command, t))
        if telemetry and self.controller.telemetry is not None:
            self.telemetry_pub.publish(codec.encode_telemetry(self.controller.telemetry, t,
                                                              sum(self.rejected.values())))
        self.answered_step = command.step
        self.measurement = None
        for step in [s for s in self.inbox if s <= command.step]:
            del self.inbox[step]
