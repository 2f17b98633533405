"""Conversion between the BB84 exchange's messages (:mod:`qsdc_ros.security.bb84_messages`) and ``qsdc_msgs``.

``qsdc_msgs/QubitBatch`` carries a :class:`~qsdc_ros.security.bb84_messages.QubitBatch` (its density matrices
as flat real and imaginary parts), ``qsdc_msgs/KeyExchangeMessage`` a
:class:`~qsdc_ros.security.bb84_messages.ClassicalMessage` (its payload as JSON). Reading checks the structure
only (lengths, JSON); what the exchange can use is judged by
:class:`~qsdc_ros.security.der_exchange.DerKeyExchange`. Anything that is not a message raises
:class:`~qsdc_ros.security.der_exchange.ExchangeRejected`, never something else.
"""

from __future__ import annotations

import array
import json

import numpy as np
from qsdc_msgs.msg import KeyExchangeMessage
from qsdc_msgs.msg import QubitBatch as QubitBatchMsg
from rclpy.serialization import deserialize_message

from ...security.bb84_messages import ClassicalMessage, QubitBatch
from ...security.der_exchange import ExchangeRejected


def encode_batch(batch: QubitBatch) -> QubitBatchMsg:
    """The ``qsdc_msgs/QubitBatch`` of ``batch`` ((n, 2, 2) density matrices, dimensionless)."""
    states = np.asarray(batch.states, dtype=complex)
    msg = QubitBatchMsg(source_der=int(batch.link[0]), destination_der=int(batch.link[1]), start=int(batch.start),
                        count=len(states), dim=2)
    msg.real = array.array("d", np.ascontiguousarray(states.real).tobytes())
    msg.imag = array.array("d", np.ascontiguousarray(states.imag).tobytes())
    return msg


def decode_batch(msg) -> QubitBatch:
    """The batch a ``qsdc_msgs/QubitBatch`` carries (its matrices not yet validated).

    Raises
    ------
    ExchangeRejected
        ``size`` when ``dim`` is not 2 or the part lengths do not match ``count``.
    """
    count, dim = int(msg.count), int(msg.dim)
    real, imag = np.asarray(msg.real, dtype=float), np.asarray(msg.imag, dtype=float)
    if dim != 2 or len(real) != 4 * count or len(imag) != 4 * count:
        raise ExchangeRejected("size", f"a batch of {count} qubits of dim {dim} with {len(real)} real and "
                                       f"{len(imag)} imaginary parts (expected dim 2 and {4 * count} of each)")
    states = (real + 1j * imag).reshape(count, 2, 2)
    return QubitBatch((int(msg.source_der), int(msg.destination_der)), int(msg.start), states)


def encode_message(m: ClassicalMessage) -> KeyExchangeMessage:
    """The ``qsdc_msgs/KeyExchangeMessage`` of ``m`` (payload as compact JSON)."""
    return KeyExchangeMessage(source_der=int(m.link[0]), destination_der=int(m.link[1]), sender=m.sender,
                              seq=int(m.seq), kind=m.kind, payload=json.dumps(m.payload, separators=(",", ":")),
                              auth_tag=list(m.tag))


def decode_message(msg) -> ClassicalMessage:
    """The classical message a ``qsdc_msgs/KeyExchangeMessage`` carries (its tag not yet checked).

    Raises
    ------
    ExchangeRejected
        ``undecodable`` when the payload is not a JSON object.
    """
    try:
        payload = json.loads(msg.payload)
    except ValueError as exc:
        raise ExchangeRejected("undecodable", f"the payload is not JSON: {exc}") from None
    if not isinstance(payload, dict):
        raise ExchangeRejected("undecodable", f"the payload is a JSON {type(payload).__name__}, not an object")
    return ClassicalMessage((int(msg.source_der), int(msg.destination_der)), str(msg.sender), int(msg.seq),
                            str(msg.kind), payload, bytes(msg.auth_tag))


def read(data: bytes, msg_type):
    """Deserialize raw CDR bytes as ``msg_type``; ExchangeRejected ``undecodable`` if they are not one."""
    try:
        return deserialize_message(data, msg_type)
    except Exception as exc:
        raise ExchangeRejected("undecodable", f"{type(exc).__name__}: {exc}".strip()) from None


def read_batch(data: bytes) -> QubitBatch:
    """The batch of a ``qsdc_msgs/QubitBatch``'s bytes (ExchangeRejected otherwise)."""
    return decode_batch(read(data, QubitBatchMsg))


def read_message(data: bytes) -> ClassicalMessage:
    """The classical message of a ``qsdc_msgs/KeyExchangeMessage``'s bytes (ExchangeRejected otherwise)."""
    return decode_message(read(data, KeyExchangeMessage))
