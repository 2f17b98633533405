"""The messages of a BB84 exchange on one directed link, as plain data a transport can carry.

Two kinds: :class:`QubitBatch` travels on the quantum channel (sender to
receiver, density matrices, as the channel packets do), :class:`ClassicalMessage`
on the authenticated classical link in either direction. A classical message
carries a kind, a JSON payload (bit strings as hex of :func:`numpy.packbits`)
and an HMAC-SHA256 tag under the link's pre-shared authentication key over
its canonical bytes (:meth:`ClassicalMessage.signed_bytes`); an eavesdropper
may read every classical message but cannot forge or alter one.

Kinds, in protocol order (A = sender "alice", B = receiver "bob"):

========== ==== ==================================================================
kind       from payload
========== ==== ==================================================================
bases      B    ``bases``: B's measurement bases (0 = Z, 1 = X), all qubits
sift       A    ``bases``: A's bases; ``sample``: mask over the sifted positions
                kept for error estimation; ``bits``: A's bits there
estimate   B    ``bits``: B's bits at the sample (both now know the QBER; above
                the abort threshold both stop here)
parities   A    ``pass``, ``seed`` (permutation), ``block``, ``parities`` of the blocks
query      B    ``pass``, ``ranges``: [pass, start, end) spans (shuffled positions of that pass)
answer     A    ``pass``, ``parities`` of the asked spans
pass_done  B    ``pass``: no more questions in this pass
verify     A    ``seed``, ``hash``: a 64-bit universal hash of A's corrected key
verified   B    ``ok``: whether B's key hashes the same
amplify    A    ``seed``, ``length``: the Toeplitz matrix and the final key length
abort      A/B  ``reason``
========== ==== ==================================================================
"""

from __future__ import annotations

import hashlib
import hmac
import json
from dataclasses import dataclass, field

import numpy as np

KINDS = ("bases", "sift", "estimate", "parities", "query", "answer", "pass_done", "verify", "verified", "amplify",
         "abort")


def pack_bits(bits: np.ndarray) -> str:
    """0/1 array -> hex string of its packed bytes (the length travels separately or is known)."""
    return np.packbits(np.asarray(bits, dtype=np.uint8)).tobytes().hex()


def unpack_bits(text: str, n: int) -> np.ndarray:
    """Inverse of :func:`pack_bits` for ``n`` bits."""
    return np.unpackbits(np.frombuffer(bytes.fromhex(text), dtype=np.uint8))[:n].astype(np.uint8)


@dataclass
class QubitBatch:
    """Qubits ``start`` .. ``start + len(states) - 1`` of the exchange on ``link``, on the quantum channel.

    Attributes
    ----------
    link : (int, int)
        The directed link (sender, receiver).
    start : int
        Index of the first qubit.
    states : numpy.ndarray
        (n, 2, 2) complex density matrices.
    """

    link: tuple[int, int]
    start: int
    states: np.ndarray


@dataclass
class ClassicalMessage:
    """One authenticated classical message of the exchange on ``link``.

    Attributes
    ----------
    link : (int, int)
        The directed link whose exchange this belongs to.
    sender : {"alice", "bob"}
        The link's sender (alice) or receiver (bob).
    seq : int
        Per-sender sequence number, from 0: a replayed or reordered message is refused.
    kind : str
        One of :data:`KINDS`.
    payload : dict
        JSON-serializable content.
    tag : bytes
        HMAC-SHA256 of :meth:`signed_bytes`.
    """

    link: tuple[int, int]
    sender: str
    seq: int
    kind: str
    payload: dict = field(default_factory=dict)
    tag: bytes = b""

    def signed_bytes(self) -> bytes:
        """The canonical bytes the tag covers: every field but the tag, as sorted compact JSON."""
        body = {"link": list(self.link), "sender": self.sender, "seq": self.seq, "kind": self.kind,
                "payload": self.payload}
        return b"qsdc bb84 " + json.dumps(body, sort_keys=True, separators=(",", ":")).encode()

    def sign(self, key: bytes) -> ClassicalMessage:
        """Set the tag under ``key``; returns self."""
        self.tag = hmac.new(key, self.signed_bytes(), hashlib.sha256).digest()
        return self

    def verify(self, key: bytes) -> bool:
        """True when the tag is right under ``key`` (constant-time comparison)."""
        return hmac.compare_digest(hmac.new(key, self.signed_bytes(), hashlib.sha256).digest(), bytes(self.tag))
