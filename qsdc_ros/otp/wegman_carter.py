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

The BB84 blocks' own post-processing messages (:mod:`qsdc_ros.link.block_messages`) are tagged the same way; those
longer than :data:`SHORT_MESSAGE_BYTES` over GF(2^127 - 1) in 15-byte words (:data:`MESSAGE_PRIME`): a block's
detections message runs to hundreds of MB on a slow link (a ghz-ingaas block: 207 MB), and over GF(2^61 - 1) its
3e7 words would allow a forgery with probability 1.3e-11 a block, more than the block's own eps_sec; over the
wider field it is ~1e-31. Their hash key (127 bits) is the link's, taken with the first such tag; each tag takes a
fresh pad of its field's bits.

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
#: the field of the BB84 messages' tags: the Mersenne prime 2^127 - 1
MESSAGE_PRIME = (1 << 127) - 1
#: key bits per hash key and per pad of a BB84 message's tag
MESSAGE_KEY_BITS = 127
_MESSAGE_WORD = 15
#: the longest BB84 message tagged over GF(2^61 - 1) (bytes): 1024 words, a forgery bound <= 4.5e-16
SHORT_MESSAGE_BYTES = 1024 * _WORD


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


def is_long(data_bytes: int) -> bool:
    """True for a BB84 message of ``data_bytes`` bytes tagged over GF(2^127 - 1) (longer than
    :data:`SHORT_MESSAGE_BYTES`)."""
    return data_bytes > SHORT_MESSAGE_BYTES


def message_tag_bits(data_bytes: int) -> int:
    """The pad bits of a BB84 message's tag (bits): :data:`KEY_BITS`, or :data:`MESSAGE_KEY_BITS` for a long one."""
    return MESSAGE_KEY_BITS if is_long(data_bytes) else KEY_BITS


def message_forgery_bound(data_bytes: int) -> float:
    """The forgery bound of a BB84 message's tag (dimensionless): :func:`forgery_bound`, or for a long message
    (l + 1)/p over GF(2^127 - 1), l its 15-byte words."""
    if not is_long(data_bytes):
        return forgery_bound(data_bytes)
    return (-(-data_bytes // _MESSAGE_WORD) + 1) / MESSAGE_PRIME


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
