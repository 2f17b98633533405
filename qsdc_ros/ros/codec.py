"""Conversion between the core's plain data and the ``qsdc_msgs`` interfaces.

Decoding validates everything that arrives from a link: a malformed packet
raises :class:`PacketRejected` with a ``reason`` code, never a crash.
"""

from __future__ import annotations

import numpy as np
from builtin_interfaces.msg import Time
from qsdc_msgs.msg import ChannelPacket, DensityMatrix

from ..control.signals import TwinPair
from ..quantum.validation import DensityMatrixError, density_matrix_from_parts


class PacketRejected(ValueError):
    """A channel packet failed a check; ``reason`` is a short code (e.g. ``not_hermitian``, ``wrong_source``)."""

    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


def stamp_of(t: float) -> Time:
    """A ``builtin_interfaces/Time`` for simulated time ``t`` (s)."""
    ns = int(round(t * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def seconds_of(stamp: Time) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def encode_density_matrix(rho: np.ndarray) -> DensityMatrix:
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
    if expected_source is not None and msg.source_der != expected_source:
        raise PacketRejected("wrong_source", f"packet claims source DER {msg.source_der} on the link from DER "
                                             f"{expected_source}")
    if expected_destination is not None and msg.destination_der != expected_destination:
        raise PacketRejected("wrong_destination", f"packet for DER {msg.destination_der} arrived at DER "
                                                  f"{expected_destination}")
    twins = []
    for name in ("first_twin", "second_twin"):
        try:
            twins.append(decode_density_matrix(getattr(msg, name)))
        except DensityMatrixError as exc:
            raise PacketRejected(exc.defect, f"{name}: {exc}") from None
    return TwinPair(*twins)
