"""Wegman-Carter authentication: a polynomial universal hash over GF(p), p = 2^61 - 1, one-time padded.

The message is cut into 7-byte words m_1 .. m_l (the last one zero-filled) and
its byte length is appended as m_(l+1); with the hash key r in GF(p),

    h_r(m) = sum_k m_k r^(l + 2 - k)  (mod p),

a polynomial of degree l + 1 in r without constant term. Two different messages
of at most l words collide for at most l + 1 values of r, so for a uniform r the
family is (l + 1)/p-almost-Delta-universal under addition mod p. The tag is

    tag = (h_r(m) + s) mod p,

with s a fresh uniform pad in GF(p) per message: whatever an attacker saw of earlier
tags (each padded anew), a forgery succeeds with probability at most (l + 1)/p
(Wegman and Carter, JCSS 22 (1981); for a channel packet of ~150 bytes, about 1e-17).
The hash key may be reused; the pad may not. The pad is drawn from 61 key bits,
and drawn again when they spell p itself (probability 2^-61), so that it is uniform.

:class:`WegmanCarterTags` tags and checks the packets of a DER's links with the hash
key and the step pads of their streams (:mod:`.stream`), and counts the tags it checked.
"""

from __future__ import annotations

import hmac
from collections import Counter

#: the Mersenne prime 2^61 - 1
PRIME = (1 << 61) - 1
#: key bits per hash key and per pad
KEY_BITS = 61
#: bytes of a tag on the wire
TAG_BYTES = 8
_WORD = 7


def poly_hash(key: int, data: bytes) -> int:
    """h_key(data) in [0, p): Horner's rule over the 7-byte words of ``data`` and its length."""
    if not 0 <= key < PRIME:
        raise ValueError("the hash key lies in [0, p)")
    h = 0
    for k in range(0, len(data), _WORD):
        h = (h + int.from_bytes(data[k:k + _WORD], "little")) * key % PRIME
    return (h + len(data)) * key % PRIME


def tag(key: int, pad: int, data: bytes) -> bytes:
    """The tag of ``data`` under hash key ``key`` and pad ``pad`` (both in [0, p)), 8 bytes little-endian."""
    if not 0 <= pad < PRIME:
        raise ValueError("the pad lies in [0, p)")
    return ((poly_hash(key, data) + pad) % PRIME).to_bytes(TAG_BYTES, "little")


def forgery_bound(data_bytes: int) -> float:
    """The probability (dimensionless) that a forged message of ``data_bytes`` bytes passes: (l + 1)/p."""
    return (-(-data_bytes // _WORD) + 1) / PRIME


class WegmanCarterTags:
    """Packet tags of a DER's links, with the interface of :class:`~qsdc_ros.security.keystore.Keystore`
    (``tag``, ``verify``) plus the step whose pad a tag uses.

    Parameters
    ----------
    keys : OtpLinkKeys
        The DER's pools (:class:`~qsdc_ros.otp.keyring.OtpLinkKeys`): ``keys.stream(i, j)`` gives a link's pads.

    Attributes
    ----------
    verified : Counter
        (source, destination) -> tags checked on that link (each one a forgery's chance, :func:`forgery_bound`).
    """

    per_step = True

    def __init__(self, keys):
        self.keys = keys
        self.verified: Counter = Counter()

    def tag(self, source: int, destination: int, data: bytes, step: int) -> bytes:
        """The tag of ``data`` on link source>destination at ``step``; KeyError when the step has no pad."""
        out = self.keys.stream(source, destination).tag(step, data)
        if out is None:
            raise KeyError(f"link {source}>{destination} has no key bits for step {step}")
        return out

    def verify(self, source: int, destination: int, data: bytes, tag: bytes, step: int) -> bool:
        """True when ``tag`` is the tag of ``data`` at ``step`` (KeyError when the step has no pad)."""
        expected = self.tag(source, destination, data, step)
        self.verified[(source, destination)] += 1
        return hmac.compare_digest(expected, bytes(tag))
