"""The hand-written CDR of the hot path against rclpy's own serialization, both ways."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from qsdc_msgs.msg import ChannelPacket, ClassicalPacket, PlantState
from qsdc_msgs.msg import Command as CommandMsg
from qsdc_msgs.msg import Measurement as MeasurementMsg
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock

from qsdc_ros.control.signals import Command, Measurement, Telemetry, TwinPair
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.ros.transport import codec, wire

pytestmark = pytest.mark.ros
CASES = settings(max_examples=300, deadline=None, derandomize=True)
finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
times = st.floats(min_value=0.0, max_value=1e6, allow_nan=False)
steps = st.integers(0, 2 ** 63)
ids = st.integers(0, 2 ** 16 - 1)


def same(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


@CASES
@given(theta=st.floats(0.01, 3.1), phi=st.floats(-3.1, 3.1), purity=st.floats(0.05, 1.0), step=steps,
       src=ids, dst=ids, t=times, tag=st.binary(max_size=40))
def test_channel_packets_match_rclpy_both_ways(theta, phi, purity, step, src, dst, t, tag):
    rho, sigma = qubit_state(theta, phi, purity), qubit_state(phi % 3.0 + 0.05, theta, purity)
    reference = codec.encode_channel_packet(TwinPair(rho, sigma), src, dst, step, t)
    reference.auth_tag = list(tag)
    ours = wire.encode_channel(wire.channel_parts(rho, sigma), src, dst, step, t, tag)
    back = deserialize_message(ours, ChannelPacket)
    assert back == reference  # every field, exactly
    read = wire.decode_channel(serialize_message(reference))
    assert isinstance(read, wire.ChannelFields)
    for name in ("step", "source_der", "destination_der"):
        assert getattr(read, name) == getattr(reference, name)
    assert (read.stamp.sec, read.stamp.nanosec) == (reference.stamp.sec, reference.stamp.nanosec)
    assert bytes(read.auth_tag) == tag
    for twin in ("first_twin", "second_twin"):
        assert list(getattr(read, twin).real) == list(getattr(reference, twin).real)
        assert list(getattr(read, twin).imag) == list(getattr(reference, twin).imag)
    assert codec.tag_of(read, _Keys()) == codec.tag_of(reference, _Keys())  # the HMAC sees the same fields


class _Keys:
    """A stand-in keystore: the 'tag' is the canonical byte string itself."""

    def tag(self, source, destination, data):
        return data


def test_unusual_channel_shapes_are_read_through_rclpy_and_garbage_is_a_wire_error():
    odd = ChannelPacket(step=3, source_der=1, destination_der=2)
    odd.first_twin.dim, odd.first_twin.real, odd.first_twin.imag = 3, [0.5] * 9, [0.0] * 9
    read = wire.decode_channel(serialize_message(odd))
    assert isinstance(read, ChannelPacket) and read.first_twin.dim == 3
    with pytest.raises(codec.PacketRejected) as info:
        codec.decode_channel_packet(read, 1, 2)
    assert info.value.reason == "size"
    for garbage in (b"", b"\x00\x01\x00\x00", b"\x00\x01\x00\x00" + b"\xff" * 300, b"not cdr at all"):
        with pytest.raises(wire.WireError):
            wire.decode_channel(garbage)


@CASES
@given(step=steps, der=ids, connected=st.booleans(), neighbours=st.lists(ids, max_size=20), values=st.lists(
    finite, min_size=5, max_size=5), t=times)
def test_measurements_match_rclpy_both_ways(step, der, connected, neighbours, values, t):
    m = Measurement(step, t, der, connected, tuple(neighbours), *values)
    reference = codec.encode_measurement(m)
    assert deserialize_message(wire.encode_measurement(m), MeasurementMsg) == reference
    back = wire.decode_measurement(serialize_message(reference))
    assert back == codec.decode_measurement(reference)


@CASES
@given(step=steps, der=ids, secondary=finite | st.just(math.nan), phase=finite,
       telemetry=st.none() | st.lists(finite, min_size=4, max_size=4), rejected=st.integers(0, 2 ** 32 - 1), t=times)
def test_commands_and_their_telemetry_match_rclpy_both_ways(step, der, secondary, phase, telemetry, rejected, t):
    c = Command(step, der, secondary, phase)
    tel = None if telemetry is None else Telemetry(step, der, phase, telemetry[0], tuple(telemetry[1:]))
    reference = codec.encode_command(c, t, tel, rejected)
    back = deserialize_message(wire.encode_command(c, t, tel, rejected), CommandMsg)
    fields = ("step", "der_id", "stamp", "rejected_packets")
    assert [getattr(back, f) for f in fields] == [getattr(reference, f) for f in fields]
    for f in ("secondary", "phase", "pinner", "bloch_x", "bloch_y", "bloch_z"):
        assert same(getattr(back, f), getattr(reference, f)), f
    command, read_tel = wire.decode_report(serialize_message(reference))
    assert (command.step, command.der_id, command.phase) == (step, der, phase) and same(command.secondary, secondary)
    assert read_tel == tel and codec.decode_telemetry(reference) == tel


@CASES
@given(value=finite, step=steps, src=ids, dst=ids, t=times, tag=st.binary(max_size=40))
def test_classical_packets_match_rclpy_both_ways(value, step, src, dst, t, tag):
    reference = codec.encode_classical_packet(value, src, dst, step, t)
    reference.auth_tag = list(tag)
    assert deserialize_message(wire.encode_classical(value, src, dst, step, t, tag), ClassicalPacket) == reference
    read = wire.decode_classical(serialize_message(reference))
    assert (read.value, read.step, read.source_der, read.destination_der, bytes(read.auth_tag)) == (
        value, step, src, dst, tag)


@CASES
@given(names=st.lists(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_0123456789", min_size=1, max_size=12),
                      min_size=1, max_size=30), step=steps, t=times, data=st.data())
def test_plant_state_and_clock_match_rclpy(names, step, t, data):
    values = data.draw(st.lists(finite | st.just(math.nan), min_size=len(names), max_size=len(names)))
    back = deserialize_message(wire.PlantStateEncoder(names).encode(step, t, values), PlantState)
    assert list(back.names) == names and back.step == step and back.stamp == codec.stamp_of(t)
    assert all(same(a, b) for a, b in zip(back.values, values, strict=True)) and len(back.values) == len(values)
    assert deserialize_message(wire.encode_clock(t), Clock).clock == codec.stamp_of(t)


def test_padding_bytes_do_not_matter_to_the_decoders():
    """CDR leaves padding unspecified (rclpy's own bytes carry garbage there): flip every padding byte."""
    rho = qubit_state(1.0, 0.4)
    good = wire.encode_channel(wire.channel_parts(rho, rho), 1, 2, 7, 0.07)
    padding = [4 + k for k in (28, 29, 30, 31, 68, 69, 70, 71, 148, 149, 150, 151)]
    noisy = bytearray(good)
    for k in padding:
        noisy[k] = 0xA5
    a, b = wire.decode_channel(good), wire.decode_channel(bytes(noisy))
    assert np.array_equal(a.first_twin.real, b.first_twin.real) and a.step == b.step
    assert deserialize_message(bytes(noisy), ChannelPacket) == deserialize_message(good, ChannelPacket)


def test_the_certificate_charges_the_bytes_a_channel_packets_tag_covers():
    from qsdc_ros.engine.certificate import CHANNEL_PACKET_BYTES

    pair = TwinPair(qubit_state(0.3, 1.1), qubit_state(0.3, 1.1))
    msg = codec.encode_channel_packet(pair, 1, 2, 12345, 123.45)
    assert len(codec._signed_bytes(msg)) == CHANNEL_PACKET_BYTES
