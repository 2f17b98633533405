"""Conversion between the core's plain data and the ``qsdc_msgs`` interfaces.

Decoding validates everything that arrives from a link: a malformed packet
raises :class:`PacketRejected` with a ``reason`` code, never a crash.
"""

from __future__ import annotations

import math
import struct

import numpy as np
from builtin_interfaces.msg import Time
from qsdc_msgs.msg import ChannelPacket, ClassicalPacket, DensityMatrix
from qsdc_msgs.msg import Command as CommandMsg
from qsdc_msgs.msg import Measurement as MeasurementMsg

from ...control.signals import Command, Measurement, Telemetry, TwinPair
from ...quantum.validation import DensityMatrixError, density_matrix_from_parts
from . import wire


class PacketRejected(ValueError):
    """A channel packet failed a check; ``reason`` is a short code (e.g. ``not_hermitian``, ``wrong_source``)."""

    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


def stamp_of(t: float) -> Time:
    """A ``builtin_interfaces/Time`` for simulated time ``t`` (s)."""
    ns = round(t * 1e9)
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def seconds_of(stamp: Time) -> float:
    """Simulated time (s) of a ``builtin_interfaces/Time``."""
    return stamp.sec + 1e-9 * stamp.nanosec


def encode_density_matrix(rho: np.ndarray) -> DensityMatrix:
    """A ``qsdc_msgs/DensityMatrix`` of ``rho`` (row-major real and imaginary parts, dimensionless)."""
    rho = np.asarray(rho, dtype=complex)
    msg = DensityMatrix()
    msg.dim = rho.shape[0]
    msg.real = rho.real.ravel().tolist()
    msg.imag = rho.imag.ravel().tolist()
    return msg


def decode_density_matrix(msg: DensityMatrix) -> np.ndarray:
    """Validated 2x2 density matrix of a message; raises DensityMatrixError naming the defect."""
    return density_matrix_from_parts(msg.dim, msg.real, msg.imag)


def encode_channel_packet(pair: TwinPair, source: int, destination: int, step: int, t: float) -> ChannelPacket:
    """The channel packet carrying ``pair`` from DER ``source`` to ``destination`` at ``step`` (time ``t``, s)."""
    msg = ChannelPacket()
    msg.stamp = stamp_of(t)
    msg.step = step
    msg.source_der = source
    msg.destination_der = destination
    msg.first_twin = encode_density_matrix(pair.first)
    msg.second_twin = encode_density_matrix(pair.second)
    return msg


def _check_link(msg, expected_source, expected_destination) -> None:
    if expected_source is not None and msg.source_der != expected_source:
        raise PacketRejected("wrong_source", f"packet claims source DER {msg.source_der} on the link from DER "
                                             f"{expected_source}")
    if expected_destination is not None and msg.destination_der != expected_destination:
        raise PacketRejected("wrong_destination", f"packet for DER {msg.destination_der} arrived at DER "
                                                  f"{expected_destination}")


def decode_channel_packet(msg: ChannelPacket, expected_source: int | None = None,
                          expected_destination: int | None = None) -> TwinPair:
    """Check a received packet and return its twin pair.

    Raises
    ------
    PacketRejected
        ``wrong_source`` / ``wrong_destination`` when the ids do not match the link
        the packet came in on, else the density-matrix defect of either twin
        (``size``, ``shape``, ``not_finite``, ``not_hermitian``, ``trace``, ``not_positive``).
    """
    _check_link(msg, expected_source, expected_destination)
    first, second = msg.first_twin, msg.second_twin
    try:
        rho = decode_density_matrix(first)
    except DensityMatrixError as exc:
        raise PacketRejected(exc.defect, f"first_twin: {exc}") from None
    if first.dim == second.dim and list(first.real) == list(second.real) and list(first.imag) == list(second.imag):
        return TwinPair(rho, rho)  # identical twins, as honest senders send them: one matrix (the controller
                                   # then evolves one register for both, as in process)
    try:
        return TwinPair(rho, decode_density_matrix(second))
    except DensityMatrixError as exc:
        raise PacketRejected(exc.defect, f"second_twin: {exc}") from None


# --- plant <-> DER ---------------------------------------------------------------
def encode_measurement(m: Measurement) -> MeasurementMsg:
    """The ``qsdc_msgs/Measurement`` of ``m`` (its stamp is ``m.t``, s; quantities in the units of the .msg)."""
    msg = MeasurementMsg()
    msg.stamp = stamp_of(m.t)
    msg.step = m.step
    msg.der_id = m.der_id
    msg.connected = m.connected
    msg.neighbors = list(m.neighbors)
    msg.sharing_signal = m.sharing_signal
    msg.droop_gain = m.droop_gain
    msg.output = m.output
    msg.local_value = m.local_value
    msg.mixing_purity = m.mixing_purity
    return msg


def decode_measurement(msg: MeasurementMsg) -> Measurement:
    """The core's Measurement from a ``qsdc_msgs/Measurement``."""
    return Measurement(int(msg.step), seconds_of(msg.stamp), int(msg.der_id), bool(msg.connected),
                       tuple(int(j) for j in msg.neighbors), msg.sharing_signal, msg.droop_gain, msg.output,
                       msg.local_value, msg.mixing_purity)


def encode_command(c: Command, t: float, telemetry: Telemetry | None = None, rejected: int = 0) -> CommandMsg:
    """The ``qsdc_msgs/Command`` of ``c`` stamped at simulated time ``t`` (s), with the DER's ``telemetry`` of the
    step (NaN fields without) and its count of ``rejected`` packets."""
    msg = CommandMsg()
    msg.stamp = stamp_of(t)
    msg.step = c.step
    msg.der_id = c.der_id
    msg.secondary = c.secondary
    msg.phase = c.phase
    if telemetry is None:
        msg.pinner = msg.bloch_x = msg.bloch_y = msg.bloch_z = math.nan
    else:
        msg.pinner = telemetry.pinner
        msg.bloch_x, msg.bloch_y, msg.bloch_z = (float(v) for v in telemetry.bloch)
    msg.rejected_packets = rejected
    return msg


def decode_command(msg: CommandMsg) -> Command:
    """The core's Command from a ``qsdc_msgs/Command``."""
    return wire.report_of(msg)[0]


def decode_telemetry(msg: CommandMsg) -> Telemetry | None:
    """The DER's Telemetry carried by a ``qsdc_msgs/Command``; None when it carries none (NaN pinner)."""
    return wire.report_of(msg)[1]


def encode_classical_packet(value: float, source: int, destination: int, step: int, t: float) -> ClassicalPacket:
    """The DAPI packet carrying ``value`` (the sharing signal, in its unit) from ``source`` to ``destination``."""
    msg = ClassicalPacket()
    msg.stamp = stamp_of(t)
    msg.step = step
    msg.source_der = source
    msg.destination_der = destination
    msg.value = float(value)
    return msg


def decode_classical_packet(msg: ClassicalPacket, expected_source: int | None = None,
                            expected_destination: int | None = None) -> float:
    """The DAPI value of a received packet (Hz or V); raises PacketRejected."""
    _check_link(msg, expected_source, expected_destination)
    if not math.isfinite(msg.value):
        raise PacketRejected("not_finite", f"classical value is {msg.value}")
    return float(msg.value)


# --- authentication ------------------------------------------------------------------
def _signed_bytes(msg) -> bytes:
    """A canonical byte string of every field but the tag: what the tag covers (step and link ids included).

    Not the CDR serialization: CDR leaves its alignment padding bytes
    unspecified, so the same message can serialize to different bytes.
    """
    head = struct.pack("<QiIHH", msg.step, msg.stamp.sec, msg.stamp.nanosec, msg.source_der, msg.destination_der)
    if isinstance(msg, ClassicalPacket):
        return b"classical" + head + struct.pack("<d", msg.value)
    parts = [b"channel", head]
    for twin in (msg.first_twin, msg.second_twin):
        parts.append(struct.pack("<III", twin.dim, len(twin.real), len(twin.imag)))
        parts.append(struct.pack(f"<{len(twin.real)}d", *twin.real))
        parts.append(struct.pack(f"<{len(twin.imag)}d", *twin.imag))
    return b"".join(parts)


def sign_packet(msg, keystore) -> None:
    """Set ``msg.auth_tag`` to the HMAC of the packet under its link's key."""
    msg.auth_tag = list(tag_of(msg, keystore))


def check_tag(msg, keystore, source: int, destination: int) -> None:
    """Raise PacketRejected (``missing_tag`` / ``bad_tag``, ``no_key`` on a link without a key) unless the tag is
    right for the link it came on."""
    if len(msg.auth_tag) == 0:
        raise PacketRejected("missing_tag", "packet has no authentication tag")
    try:
        good = keystore.verify(source, destination, _signed_bytes(msg), bytes(msg.auth_tag), *_step_of(msg, keystore))
    except KeyError as exc:  # a link without a key (its BB84 exchange aborted): nothing on it is genuine
        raise PacketRejected("no_key", exc.args[0]) from None
    if not good:
        raise PacketRejected("bad_tag", "authentication tag does not match the packet")


class LinkCodec:
    """How a controller kind's link payloads travel as raw CDR bytes (see :mod:`qsdc_ros.ros.transport.wire`; the
    message type is the plan topic's).

    ``prepare(payload)`` once per step, then ``encode(prepared, source, destination, step, t, tag)`` per
    destination; ``fields(prepared, source, destination, step, t)`` is what an HMAC tag covers; on the
    receiving side ``read(bytes)`` (WireError) and ``check(fields, source, destination)`` (PacketRejected).
    """

    __slots__ = ("check", "encode", "fields", "prepare", "read")

    def __init__(self, prepare, encode, fields, read, check):
        self.prepare, self.encode, self.fields, self.read, self.check = prepare, encode, fields, read, check


def _channel_fields(parts, source, destination, step, t):
    sec, nanosec = wire._stamp(t)
    r1, i1, r2, i2 = parts
    return wire.ChannelFields(wire.Stamp(sec, nanosec), step, source, destination, wire.Twin(2, r1, i1),
                              wire.Twin(2, r2, i2), b"")


def _classical_fields(value, source, destination, step, t):
    sec, nanosec = wire._stamp(t)
    return wire.ClassicalFields(wire.Stamp(sec, nanosec), step, source, destination, float(value), b"")


#: by the ``link`` of the controller registry
LINK_CODECS: dict[str | None, LinkCodec] = {
    "quantum": LinkCodec(lambda pair: wire.channel_parts(pair.first, pair.second), wire.encode_channel,
                         _channel_fields, wire.decode_channel, decode_channel_packet),
    "classical": LinkCodec(float, wire.encode_classical, _classical_fields, wire.decode_classical,
                           decode_classical_packet)}


def _step_of(msg, keystore) -> tuple:
    """``(step,)`` for tags whose key changes every step (Wegman-Carter pads: ``keystore.per_step``), else ()."""
    return (int(msg.step),) if getattr(keystore, "per_step", False) else ()


def tag_of(fields, keystore) -> bytes:
    """The tag of a packet's ``fields`` (a message or wire fields) under its link's key: HMAC, or with the
    one-time-pad pools a Wegman-Carter tag padded with the step's key bits."""
    return keystore.tag(fields.source_der, fields.destination_der, _signed_bytes(fields), *_step_of(fields, keystore))
