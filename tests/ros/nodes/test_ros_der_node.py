"""A DER node fed scripted measurements and neighbour packets, in this process (own Context and domain)."""

from __future__ import annotations

import signal

import numpy as np
import pytest
import rclpy
from qsdc_msgs.msg import ChannelPacket
from qsdc_msgs.msg import Command as CommandMsg
from qsdc_msgs.msg import Measurement as MeasurementMsg
from rclpy.executors import SingleThreadedExecutor

from qsdc_ros.control.signals import Measurement
from qsdc_ros.plan import build_plan, topics
from qsdc_ros.ros.nodes.der_node import DerNode
from qsdc_ros.ros.nodes.runtime import init_context, spin_until
from qsdc_ros.ros.transport import codec
from qsdc_ros.ros.transport.qos import LOCKSTEP

from der_harness import stand_in_for_der1_neighbours
from timing import deadline

pytestmark = pytest.mark.ros


@pytest.fixture
def der1(ros_domain):
    domain_id, _env = ros_domain
    ctx = init_context(domain_id=domain_id)
    der = DerNode(ctx, build_plan("three-node", "qsdc", eavesdropper=False, recorder=False), "der1")
    driver = rclpy.create_node("test_driver", context=ctx)
    commands = []
    pubs = stand_in_for_der1_neighbours(driver, commands.append)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(der)
    executor.add_node(driver)
    assert spin_until(executor, lambda: der.ready and all(p.get_subscription_count() >= 1 for p in pubs.values()),
                      deadline(20))
    yield der, pubs, commands, executor
    executor.shutdown()
    der.destroy_node()
    driver.destroy_node()
    rclpy.shutdown(context=ctx)


def test_der_is_ready_only_once_every_reader_and_writer_it_needs_is_matched(ros_domain, three_node_step_zero):
    domain_id, _env = ros_domain
    ctx = init_context(domain_id=domain_id)
    der = DerNode(ctx, build_plan("three-node", "qsdc", links="1>3"), "der1")
    plant = rclpy.create_node("stand_in_plant_and_neighbours", context=ctx)
    commands = []
    plant.create_subscription(CommandMsg, topics.command_topic(1), commands.append, LOCKSTEP)
    links = {}
    for j in (2, 3):
        plant.create_subscription(ChannelPacket, topics.channel_topic(1, j), lambda msg: None, LOCKSTEP)
        links[j] = plant.create_publisher(ChannelPacket, topics.channel_topic(j, 1), LOCKSTEP)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(der)
    executor.add_node(plant)
    try:
        spin_until(executor, lambda: der.ready, 3.0)
        assert not der.ready, "ready before the plant's measurement writer and the recorders were matched"
        measurements = plant.create_publisher(MeasurementMsg, topics.measurement_topic(1), LOCKSTEP)
        recorders = rclpy.create_node("stand_in_recorders", context=ctx)
        executor.add_node(recorders)
        recorders.create_subscription(CommandMsg, topics.command_topic(1), lambda msg: None, LOCKSTEP)
        assert spin_until(executor, lambda: measurements.get_subscription_count() >= 1, deadline(20))
        meas, pairs = three_node_step_zero.measurements[1], three_node_step_zero.pairs_to(1)
        measurements.publish(codec.encode_measurement(meas))  # arrives while DER 1 is not ready yet
        for j in (2, 3):
            links[j].publish(codec.encode_channel_packet(pairs[j], j, 1, 0, 0.0))
        spin_until(executor, lambda: der.ready, 3.0)
        assert not der.ready and not commands, "ready before the eavesdropper on 1>3 was matched"
        recorders.create_subscription(ChannelPacket, topics.channel_topic(1, 3), lambda msg: None, LOCKSTEP)
        assert spin_until(executor, lambda: der.ready and commands, deadline(20))
        # the early measurement, answered as the in-process engine answered it
        assert codec.decode_command(commands[0]).phase == three_node_step_zero.telemetry[1]["phase"]
    finally:
        executor.shutdown()
        rclpy.shutdown(context=ctx)


def test_der_node_answers_with_the_expected_command(der1, three_node_step_zero):
    """Fed the measurement and the pairs DER 1 got at step 0 of the in-process run, the node answers what the
    engine computed: the same phase, pinner and own-qubit Bloch vector, bit for bit, and the phase the engine's
    plant then took."""
    _der, pubs, commands, executor = der1
    step_zero = three_node_step_zero
    pubs["meas"].publish(codec.encode_measurement(step_zero.measurements[1]))
    for j, pair in step_zero.pairs_to(1).items():
        pubs[j].publish(codec.encode_channel_packet(pair, j, 1, 0, 0.0))
    assert spin_until(executor, lambda: commands, deadline(20)), "no command from the DER node"
    got = codec.decode_command(commands[0])
    assert (got.step, got.der_id) == (0, 1)
    tel = codec.decode_telemetry(commands[0])
    bloch = dict(zip(("bloch_x", "bloch_y", "bloch_z"), tel.bloch, strict=True))
    assert {"phase": tel.phase, "pinner": tel.pinner, **bloch} \
        == step_zero.telemetry[1]
    assert got.phase == step_zero.telemetry[1]["phase"] == step_zero.result.columns["phi_1"][1]


def malformed_packets(good: ChannelPacket):
    """(reason, packet) for each defect class, built from a valid packet."""
    def variant(edit):
        msg = codec.encode_channel_packet(codec.decode_channel_packet(good), good.source_der, good.destination_der,
                                          good.step, codec.seconds_of(good.stamp))
        edit(msg)
        return msg

    def set_entry(k, value, part="real"):
        def edit(msg):
            values = list(getattr(msg.first_twin, part))
            values[k] = value
            setattr(msg.first_twin, part, values)
        return edit

    return [
        ("not_finite", variant(set_entry(1, float("nan")))),
        ("size", variant(lambda m: setattr(m.first_twin, "real", [0.5, 0.0, 0.0]))),
        ("not_hermitian", variant(set_entry(1, 0.3, "imag"))),
        ("trace", variant(set_entry(0, 0.9))),
        ("not_positive", variant(lambda m: (setattr(m.first_twin, "real", [1.3, 0.0, 0.0, -0.3]),
                                            setattr(m.first_twin, "imag", [0.0] * 4)))),
        ("wrong_source", variant(lambda m: setattr(m, "source_der", 3))),
    ]


def test_malformed_packets_are_rejected_counted_and_the_step_goes_on(der1, capfd, three_node_step_zero):
    der, pubs, commands, executor = der1
    meas, pairs = three_node_step_zero.measurements[1], three_node_step_zero.pairs_to(1)
    good = codec.encode_channel_packet(pairs[2], 2, 1, 0, 0.0)
    bad = malformed_packets(good)
    for _reason, msg in bad:
        pubs[2].publish(msg)
    assert spin_until(executor, lambda: sum(der.rejected.values()) == len(bad), deadline(20))
    assert dict(der.rejected) == {reason: 1 for reason, _ in bad}
    pubs["meas"].publish(codec.encode_measurement(meas))
    pubs[2].publish(good)
    pubs[3].publish(codec.encode_channel_packet(pairs[3], 3, 1, 0, 0.0))
    assert spin_until(executor, lambda: commands, deadline(20))
    # the run goes on, unaffected: the in-process engine's answer
    assert codec.decode_command(commands[0]).phase == three_node_step_zero.telemetry[1]["phase"]
    pubs[2].publish(good)  # a replay of step 0 after the step is done
    assert spin_until(executor, lambda: der.rejected["stale_step"] == 1, deadline(20))
    err = capfd.readouterr().err
    for reason, _ in bad:
        assert f"rejected packet on /qsdc/channel/der2_to_der1: {reason}" in err



def test_a_flood_of_bad_packets_is_counted_in_full_and_logged_sparingly(der1, capfd, three_node_step_zero,
                                                                        monkeypatch):
    from qsdc_ros.ros.nodes import der_node

    der, pubs, _commands, executor = der1
    good = codec.encode_channel_packet(three_node_step_zero.pairs_to(1)[2], 2, 1, 0, 0.0)
    (_, nan), (_, short) = malformed_packets(good)[:2]
    monkeypatch.setattr(der_node, "REJECTION_LOG_PERIOD_S", 3600.0)  # within one period, whatever the clock
    for _ in range(40):
        pubs[2].publish(nan)
    pubs[2].publish(short)
    assert spin_until(executor, lambda: sum(der.rejected.values()) == 41, deadline(20))
    assert dict(der.rejected) == {"not_finite": 40, "size": 1}
    err = capfd.readouterr().err
    assert err.count("rejected packet on /qsdc/channel/der2_to_der1: not_finite") == 1
    assert err.count("rejected packet on /qsdc/channel/der2_to_der1: size") == 1  # each reason has its own line
    monkeypatch.setattr(der_node, "REJECTION_LOG_PERIOD_S", 0.0)  # the period is over
    pubs[2].publish(nan)
    assert spin_until(executor, lambda: der.rejected["not_finite"] == 41, deadline(20))
    err = capfd.readouterr().err
    assert "not_finite" in err and "(rejected so far: 42; 39 more like it since the last line)" in err, err

def test_disconnected_measurement_gets_a_heartbeat_not_a_step(der1):
    der, pubs, commands, executor = der1
    m = Measurement(0, 0.0, 1, False, (), 1.0)
    pubs["meas"].publish(codec.encode_measurement(m))
    assert spin_until(executor, lambda: commands, deadline(20))
    assert np.isnan(commands[0].phase) and der.controller is None  # no step: not even a controller yet


def test_packet_tags_cover_every_field_and_ignore_cdr_padding(tmp_path, three_node_step_zero):
    from qsdc_ros.security.keystore import Keystore

    keys = Keystore.generate([(1, 2)])
    path = tmp_path / "k.yaml"
    keys.save(path)
    loaded = Keystore.load(path)
    pair = three_node_step_zero.sent[1, 2]
    msg = codec.encode_channel_packet(pair, 1, 2, 7, 0.07)
    codec.sign_packet(msg, loaded)
    from rclpy.serialization import deserialize_message, serialize_message

    received = deserialize_message(serialize_message(msg), ChannelPacket)
    codec.check_tag(received, keys, 1, 2)
    for edit in (lambda m: setattr(m, "step", 8), lambda m: setattr(m, "destination_der", 3),
                 lambda m: setattr(m.first_twin, "real", [0.5, 0.0, 0.0, 0.5])):
        tampered = deserialize_message(serialize_message(msg), ChannelPacket)
        edit(tampered)
        with pytest.raises(codec.PacketRejected, match=r"bad_tag|does not match"):
            codec.check_tag(tampered, keys, 1, 2)
    with pytest.raises(codec.PacketRejected) as info:
        codec.check_tag(codec.encode_channel_packet(pair, 1, 2, 7, 0.07), keys, 1, 2)
    assert info.value.reason == "missing_tag"


def test_der_parameters_from_a_ros_params_file(tmp_path, ros_domain):
    import subprocess
    import sys

    from helpers import LineReader, stop_process

    _domain, env = ros_domain
    params = tmp_path / "der3.yaml"
    params.write_text("/**:\n  ros__parameters:\n    scenario: three-node\n    der_id: 3\n    controller: qdc\n")
    proc = subprocess.Popen([sys.executable, "-m", "qsdc_ros.cli", "der", "--ros-args", "--params-file", str(params)],
                            env=env, stderr=subprocess.PIPE, text=True)
    try:
        stderr = LineReader(proc.stderr)  # read on a thread: a quiet child cannot hold the test past its deadline
        up = stderr.wait_for(r"DER \d+ of .* up", 30)
        assert up is not None, f"no 'up' line within 30 s; the node said:\n{''.join(stderr.lines)[-3000:]}"
        assert "DER 3 of three-node up (qdc, neighbours [1, 2])" in up.string
    finally:
        status = stop_process(proc, signal.SIGINT)
    assert status == 0


def test_a_flood_of_unreadable_commands_is_counted_not_noted_one_by_one(ros_domain):
    """The plant notes the first few unreadable commands in full and counts the rest (its warnings, which go into
    summary.json, stay short under a flood); the count is on /diagnostics and noted once at the end."""
    from qsdc_ros.ros.nodes.plant_node import NOTED_REJECTIONS, PlantNode

    domain_id, _env = ros_domain
    ctx = init_context(domain_id=domain_id)
    plant = PlantNode(ctx, build_plan("three-node", "qsdc", eavesdropper=False, recorder=False))
    try:
        for k in range(500):
            plant.on_command(bytes([k % 256]) * (k % 40))
        assert plant.rejected == {"command": 500}
        assert len(plant.notes) == NOTED_REJECTIONS and all("unreadable command" in n for n in plant.notes)
        assert plant.status().values["rejected_commands"] == 500
        plant._note_rejections()
        assert plant.notes[-1].startswith("500 unreadable commands ignored in all")
    finally:
        plant.destroy_node()
        rclpy.shutdown(context=ctx)


def test_a_counted_out_der_rejoins_on_an_answer_to_any_step_after_it_was_counted_out(ros_domain):
    """With every DER counted out the plant steps every dt, so a DER's answer arrives after the plant moved on:
    an answer to a measurement sent after it was counted out is enough to rejoin, but only an answer to the
    step in progress is a command of that step."""
    from qsdc_ros.control.signals import Command
    from qsdc_ros.ros.nodes.plant_node import PlantNode
    from qsdc_ros.ros.transport import wire

    domain_id, _env = ros_domain
    ctx = init_context(domain_id=domain_id)
    plant = PlantNode(ctx, build_plan("three-node", "qsdc", eavesdropper=False, recorder=False))

    def answer(der, step):
        plant.on_command(wire.encode_command(Command(step, der, 0.0, 0.0), step * 0.01))

    try:
        plant.answering[2], plant.counted_out[2], plant.step = False, 40, 50
        answer(2, 40)  # its late answer to the step it was counted out at: not back
        assert plant.answering[2] is False and 2 not in plant.commands
        answer(2, 48)  # an answer to a later step the plant already left: back, but no command for step 50
        assert plant.answering[2] is True and 2 not in plant.commands
        assert plant.notes[-1] == "DER 2 answers again at step 50; it rejoins"
        answer(2, 50)
        assert plant.commands[2].step == 50
        answer(1, 49)  # a DER never counted out: a stale answer is ignored
        assert 1 not in plant.commands and plant.answering[1] is True
    finally:
        plant.destroy_node()
        rclpy.shutdown(context=ctx)


def test_the_plant_keeps_every_ready_announcement_that_came_before_it_took_any(ros_domain):
    """A 150-DER ring has 152 announcers (the DERs, the eavesdropper, the recorder). Announcements that all reach
    the plant's reader before its process takes one (a loaded host) are all kept: a keyless KEEP_LAST reader of
    depth 100 acknowledged and then overwrote the oldest, and the plant waited for "never ready" DERs for good."""
    from rclpy.duration import Duration
    from rclpy.executors import SingleThreadedExecutor as Executor
    from std_msgs.msg import String

    from qsdc_ros.ros.nodes.plant_node import PlantNode
    from qsdc_ros.ros.transport.qos import LATCHED

    domain_id, _env = ros_domain
    ctx = init_context(domain_id=domain_id)
    plan = build_plan("ac-ring", "qsdc", {"microgrids": "50"})
    tokens = [plan.ready_token(n) for n in plan.announcers()]
    assert len(tokens) == 152
    plant = PlantNode(ctx, plan)  # not spun until every announcement is in its reader
    driver = rclpy.create_node("test_announcers", context=ctx)
    pubs = [driver.create_publisher(String, topics.READY, LATCHED) for _ in tokens]
    executor = Executor(context=ctx)
    executor.add_node(driver)
    try:
        for pub, token in zip(pubs, tokens, strict=True):
            pub.publish(String(data=token))
        acked = lambda: all(p.get_subscription_count() >= 1 and p.wait_for_all_acked(Duration(nanoseconds=0))  # noqa
                            for p in pubs)
        assert spin_until(executor, acked, deadline(60)), "the plant's reader did not acknowledge every announcement"
        executor.add_node(plant)
        spin_until(executor, lambda: len(plant.announced) == len(tokens), deadline(20))
        assert plant.announced == set(tokens)
    finally:
        executor.shutdown()
        driver.destroy_node()
        plant.destroy_node()
        rclpy.shutdown(context=ctx)
