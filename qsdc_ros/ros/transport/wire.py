"""The lockstep's messages as CDR bytes, written and read with ``struct`` instead of message objects.

On the hot path rclpy costs more than the control: building a ChannelPacket
object field by field (the generated setters check every array element)
takes ~25 µs and converting it back to C to serialize ~10 µs; deserializing
one takes ~10 µs. The nodes publish and subscribe raw bytes instead, which
this module packs and unpacks in 1-2 µs per message. Layouts are XCDR1
little-endian as Fast DDS writes them (a 4-byte encapsulation header, every
field aligned to its size from the start of the payload); the tests check
every encoder against ``rclpy.serialization`` and every decoder on bytes
from ``serialize_message``. Unusual shapes (another matrix size, odd
lengths) fall back to ``deserialize_message``, so what arrives is judged by
the same checks either way.
"""

from __future__ import annotations

import math
import struct

from ...control.signals import Command, Measurement, Telemetry
from .message_types import message_class

#: XCDR1, little-endian, no options
HEADER = b"\x00\x01\x00\x00"
_NS = 1_000_000_000


def _stamp(t: float) -> tuple[int, int]:
    ns = round(t * 1e9)
    return ns // _NS, ns % _NS


def _seconds(sec: int, nanosec: int) -> float:
    return sec + 1e-9 * nanosec


class WireError(ValueError):
    """Bytes that are not the message they claim to be."""


# --- channel packets: two 2x2 density matrices ---------------------------------------------------
#: payload of a ChannelPacket with two 2x2 matrices, up to the tag length (188 bytes)
_CHANNEL = struct.Struct("<iIQHH" "II4x4d" "I4x4d" "II4d" "I4x4d" "I")


class Twin:
    """A DensityMatrix as read off the wire: ``dim``, ``real``, ``imag`` (the message's field names)."""

    __slots__ = ("dim", "imag", "real")

    def __init__(self, dim, real, imag):
        self.dim, self.real, self.imag = dim, real, imag


class Stamp:
    """A builtin_interfaces/Time as read off the wire."""

    __slots__ = ("nanosec", "sec")

    def __init__(self, sec, nanosec):
        self.sec, self.nanosec = sec, nanosec


class ChannelFields:
    """A ChannelPacket as read off the wire, with the message's attribute names (so the codec's checks and the
    HMAC read it like a message)."""

    __slots__ = ("auth_tag", "destination_der", "first_twin", "second_twin", "source_der", "stamp", "step")

    def __init__(self, stamp, step, source, destination, first, second, tag):
        self.stamp, self.step, self.source_der, self.destination_der = stamp, step, source, destination
        self.first_twin, self.second_twin, self.auth_tag = first, second, tag


def _parts(rho) -> tuple[list[float], list[float]]:
    flat = rho.ravel().tolist()
    return [z.real for z in flat], [z.imag for z in flat]


def channel_parts(first, second) -> tuple[list[float], list[float], list[float], list[float]]:
    """Real and imaginary parts (row-major) of two 2x2 density matrices, as the packet carries them."""
    return (*_parts(first), *_parts(second))


def encode_channel(parts, source: int, destination: int, step: int, t: float, tag: bytes = b"") -> bytes:
    """CDR bytes of a ChannelPacket carrying two 2x2 matrices given by ``parts`` (see :func:`channel_parts`)."""
    r1, i1, r2, i2 = parts
    sec, nsec = _stamp(t)
    body = _CHANNEL.pack(sec, nsec, step, source, destination, 2, 4, *r1, 4, *i1, 2, 4, *r2, 4, *i2, len(tag))
    return HEADER + body + tag


def decode_channel(data: bytes):
    """The fields of a ChannelPacket's bytes (:class:`ChannelFields`); unusual shapes through rclpy.

    Raises
    ------
    WireError
        When the bytes are not a ChannelPacket.
    """
    if len(data) >= 4 + _CHANNEL.size and data[:4] == HEADER:
        v = _CHANNEL.unpack_from(data, 4)
        if (v[5], v[6], v[11], v[16], v[17], v[22]) == (2, 4, 4, 2, 4, 4) and len(data) == 4 + _CHANNEL.size + v[27]:
            return ChannelFields(Stamp(v[0], v[1]), v[2], v[3], v[4], Twin(2, v[7:11], v[12:16]),
                                 Twin(2, v[18:22], v[23:27]), data[4 + _CHANNEL.size:])
    return _fallback(data, "ChannelPacket")


# --- classical packets ---------------------------------------------------------------------------
_CLASSICAL = struct.Struct("<iIQHH4xdI")


class ClassicalFields:
    """A ClassicalPacket as read off the wire, with the message's attribute names."""

    __slots__ = ("auth_tag", "destination_der", "source_der", "stamp", "step", "value")

    def __init__(self, stamp, step, source, destination, value, tag):
        self.stamp, self.step, self.source_der, self.destination_der = stamp, step, source, destination
        self.value, self.auth_tag = value, tag


def encode_classical(value: float, source: int, destination: int, step: int, t: float, tag: bytes = b"") -> bytes:
    """CDR bytes of a ClassicalPacket carrying ``value`` (Hz or V)."""
    sec, nsec = _stamp(t)
    return HEADER + _CLASSICAL.pack(sec, nsec, step, source, destination, float(value), len(tag)) + tag


def decode_classical(data: bytes):
    """The fields of a ClassicalPacket's bytes (:class:`ClassicalFields`); WireError if they are not one."""
    if len(data) >= 4 + _CLASSICAL.size and data[:4] == HEADER:
        v = _CLASSICAL.unpack_from(data, 4)
        if len(data) == 4 + _CLASSICAL.size + v[6]:
            return ClassicalFields(Stamp(v[0], v[1]), v[2], v[3], v[4], v[5], data[4 + _CLASSICAL.size:])
    return _fallback(data, "ClassicalPacket")


def _fallback(data: bytes, type_name: str):
    from rclpy.serialization import deserialize_message

    try:
        return deserialize_message(data, message_class(f"qsdc_msgs/msg/{type_name}"))
    except Exception as exc:  # rclpy raises RMWError (or others) for bytes that are not the type
        raise WireError(f"{type(exc).__name__}: {exc}".strip()) from None


# --- plant <-> DER -------------------------------------------------------------------------------
_MEASUREMENT_HEAD = struct.Struct("<iIQH?xI")  # 20 bytes, then the neighbour ids
_measurement_structs: dict[int, struct.Struct] = {}


def _measurement_struct(n: int) -> struct.Struct:
    s = _measurement_structs.get(n)
    if s is None:
        pad = (-(24 + 2 * n)) % 8
        s = _measurement_structs[n] = struct.Struct(f"<iIQH?xI{n}H{pad}x5d")
    return s


def encode_measurement(m: Measurement) -> bytes:
    """CDR bytes of the ``qsdc_msgs/Measurement`` of ``m``."""
    sec, nsec = _stamp(m.t)
    n = len(m.neighbors)
    return HEADER + _measurement_struct(n).pack(sec, nsec, m.step, m.der_id, m.connected, n, *m.neighbors,
                                                m.sharing_signal, m.droop_gain, m.output, m.local_value,
                                                m.mixing_purity)


def decode_measurement(data: bytes) -> Measurement:
    """The core's Measurement from a Measurement's bytes; WireError if they are not one."""
    if len(data) >= 4 + _MEASUREMENT_HEAD.size and data[:4] == HEADER:
        n = _MEASUREMENT_HEAD.unpack_from(data, 4)[5]
        if n < 1 << 16:
            s = _measurement_struct(n)
            if len(data) == 4 + s.size:
                v = s.unpack_from(data, 4)
                return Measurement(v[2], _seconds(v[0], v[1]), v[3], v[4], v[6:6 + n], *v[6 + n:])
    msg = _fallback(data, "Measurement")
    return Measurement(int(msg.step), _seconds(msg.stamp.sec, msg.stamp.nanosec), int(msg.der_id),
                       bool(msg.connected), tuple(int(j) for j in msg.neighbors), msg.sharing_signal,
                       msg.droop_gain, msg.output, msg.local_value, msg.mixing_purity)


_COMMAND = struct.Struct("<iIQH6x6dI")
_NO_TELEMETRY = (math.nan, math.nan, math.nan, math.nan)


def encode_command(c: Command, t: float, telemetry: Telemetry | None = None, rejected: int = 0) -> bytes:
    """CDR bytes of the ``qsdc_msgs/Command`` of ``c`` at simulated time ``t`` (s), with the DER's ``telemetry`` of
    the step (NaN fields without) and its count of ``rejected`` packets."""
    sec, nsec = _stamp(t)
    extra = _NO_TELEMETRY if telemetry is None else (telemetry.pinner, *telemetry.bloch)
    return HEADER + _COMMAND.pack(sec, nsec, c.step, c.der_id, c.secondary, c.phase, *extra, rejected)


def decode_report(data: bytes) -> tuple[Command, Telemetry | None]:
    """The core's Command and the DER's Telemetry (None when it sent none) from a Command's bytes;
    WireError if they are not one."""
    if len(data) == 4 + _COMMAND.size and data[:4] == HEADER:
        v = _COMMAND.unpack_from(data, 4)
        command = Command(v[2], v[3], v[4], v[5])
        return command, None if v[6] != v[6] else Telemetry(v[2], v[3], v[5], v[6], (v[7], v[8], v[9]))
    return report_of(_fallback(data, "Command"))


def report_of(msg) -> tuple[Command, Telemetry | None]:
    """The core's Command and the DER's Telemetry (None when it carries none: a NaN pinner) of a
    ``qsdc_msgs/Command`` message."""
    command = Command(int(msg.step), int(msg.der_id), msg.secondary, msg.phase)
    if math.isnan(msg.pinner):
        return command, None
    return command, Telemetry(int(msg.step), int(msg.der_id), msg.phase, msg.pinner,
                              (msg.bloch_x, msg.bloch_y, msg.bloch_z))


_CLOCK = struct.Struct("<iI")
#: the stamp and step every lockstep message but the clock starts with (Measurement, Command, PlantState,
#: ChannelPacket, ClassicalPacket): after the header, ``builtin_interfaces/Time`` then ``uint64 step``
_HEAD = struct.Struct("<iIQ")


def step_of(data: bytes) -> int:
    """The step of a Measurement, Command, PlantState, ChannelPacket or ClassicalPacket from its CDR bytes, without
    decoding the rest; WireError when they are too short or not little-endian CDR."""
    if len(data) < 4 + _HEAD.size or data[:4] != HEADER:
        raise WireError(f"{len(data)} bytes do not begin a lockstep message")
    return _HEAD.unpack_from(data, 4)[2]


def clock_seconds(data: bytes) -> float:
    """The time (s) of a ``rosgraph_msgs/Clock`` from its CDR bytes; WireError when they are not one."""
    if len(data) < 4 + _CLOCK.size or data[:4] != HEADER:
        raise WireError(f"{len(data)} bytes are not a Clock")
    return _seconds(*_CLOCK.unpack_from(data, 4))


def encode_clock(t: float) -> bytes:
    """CDR bytes of a ``rosgraph_msgs/Clock`` at simulated time ``t`` (s)."""
    return HEADER + _CLOCK.pack(*_stamp(t))


class PlantStateEncoder:
    """CDR bytes of ``qsdc_msgs/PlantState`` rows for fixed column ``names`` (their bytes are built once)."""

    def __init__(self, names: list[str]):
        blob = struct.pack("<I", len(names))
        for name in names:
            raw = name.encode() + b"\x00"
            blob += struct.pack("<I", len(raw)) + raw
            blob += b"\x00" * ((-len(blob)) % 4)
        self._names = blob
        start = 16 + len(blob) + 4  # values: count, then doubles aligned to 8
        self._pad = b"\x00" * ((-start) % 8)
        self._values = struct.Struct(f"<I{len(names)}d")
        self._head = _HEAD
        self.n = len(names)

    def encode(self, step: int, t: float, values) -> bytes:
        """The row ``values`` (floats, in the order of the names) of ``step`` at time ``t`` (s)."""
        sec, nsec = _stamp(t)
        count = self._values.pack(self.n, *values)
        return HEADER + self._head.pack(sec, nsec, step) + self._names + count[:4] + self._pad + count[4:]
