"""The key pool of one directed link: a FIFO of secret bits both ends hold identically, in simulated time.

The pool starts with a pre-shared block of ``initial_bits`` (block 0) and grows by
the BB84 blocks of the link (:class:`Refill`, blocks 1, 2, ...): a block that
completes by time t first pays the Wegman-Carter tags of its post-processing
messages (:attr:`Refill.auth_bits`, a 61-bit pad per message) from the bits the
pool holds, then adds its final key; its net gain is the difference
(:attr:`Refill.net_bits`). An aborted block adds nothing (it still pays the tags of
the messages it exchanged before it stopped), and a block whose tags the pool cannot
pay cannot be authenticated and is aborted; the reasons are kept in
:attr:`KeyPool.refills`. The steps and the tags both take the pool's oldest bits, in the
order they come: every bit is used once, both ends agree on which, and a block's
bits are spent (its ε part of the run's certificate) only once the pool has used
up the blocks before it. What supplies the refills (the
block-level simulation of the link's decoy-state BB84, or its per-pulse
exchanges) is :mod:`.supply`; the pool only takes them in time order.

The bits of block b of link i>j are drawn from the generator :func:`pool_rng`
(seed, i, j, b): a stand-in for the distilled key of that block, which both ends
hold after error correction and privacy amplification; a block that carries its
key (a per-pulse exchange's final key, :attr:`Refill.key`) gives that key instead. Both ends build their own
pool from the same seed and take bits in the same order, so they hold the same
bits without communicating; no bit is ever taken twice (the FIFO only moves on),
and every take is written in :attr:`KeyPool.ledger` with its step and purpose so
that a test can reconstruct each bit's use, and a run can say which blocks' bits
it spent (:attr:`KeyPool.bits_by_block`).
"""

from __future__ import annotations

import hashlib
import logging
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from .wegman_carter import MESSAGE_KEY_BITS, is_long

log = logging.getLogger(__name__)

#: tag of the pool's bit streams
POOL_STREAM = 0x9001
#: bytes a block's generator is drawn in at a time (its bits do not depend on how they are taken)
CHUNK_BYTES = 512


def pool_rng(seed: int, source: int, destination: int, block: int) -> np.random.Generator:
    """The generator of the bits of block ``block`` of link ``source``>``destination`` (0: the pre-shared pool)."""
    return np.random.default_rng([seed, POOL_STREAM, source, destination, block])


@dataclass(frozen=True)
class Refill:
    """One BB84 block of a link, as the pool sees it.

    Attributes
    ----------
    block : int
        Its number, from 1 (0 is the pre-shared pool).
    time_s : float
        Simulated time at which both ends hold its final key (s).
    bits : int
        Final key length (bits); 0 when aborted.
    reason : str
        Why it was aborted, or "" when it was not.
    qber : float
        The block's observed QBER in the key basis (dimensionless).
    key : bytes, optional
        The block's final key itself (a per-pulse exchange's); None: its bits come from :func:`pool_rng`.
    messages : tuple of int
        Lengths (bytes, tagged header included) of the classical messages of its post-processing, each
        authenticated by a Wegman-Carter tag the pool pays (:mod:`.supply`); () for a block that charges none.
    auth_tags : int
        Tags its messages take: one per message.
    auth_bits : int
        Pool bits the tags take (bits): a fresh 61-bit pad each; the hash key is the link's, reused.
    auth_forgery : float
        The sum of the tags' forgery bounds (dimensionless): :func:`~.wegman_carter.forgery_bound` of each
        message's length.
    """

    block: int
    time_s: float
    bits: int
    reason: str = ""
    qber: float = 0.0
    key: bytes | None = None
    messages: tuple[int, ...] = ()
    auth_tags: int = 0
    auth_bits: int = 0
    auth_forgery: float = 0.0

    @property
    def aborted(self) -> bool:
        """True when the block added no bits."""
        return self.bits <= 0

    @property
    def net_bits(self) -> int:
        """What the block adds to its pool (bits): its final key less its tags' pads; negative for an aborted
        block that paid the tags of the messages it exchanged before it stopped."""
        return self.bits - self.auth_bits


class Take(NamedTuple):
    """One run of consecutive bits taken from one block: ``bits`` bits from ``offset`` of ``block``."""

    step: int
    purpose: str
    block: int
    offset: int
    bits: int


def ledger_digest(ledger, through_step: int) -> tuple[int, str]:
    """(bits taken, SHA-256 of the ledger in hex, 16 digits) over the takes of steps up to ``through_step``: what
    two ends, or two engines, compare to show they took the same bits for the same steps."""
    h, bits = hashlib.sha256(), 0
    for take in ledger:
        if take.step <= through_step:
            h.update(f"{take.step},{take.purpose},{take.block},{take.offset},{take.bits};".encode())
            bits += take.bits
    return bits, h.hexdigest()[:16]


class BlockBits:
    """The bits of one block, drawn from :func:`pool_rng` in chunks as they are taken, or the block's own final
    key when it has one (bit k of the block is bit k % 8 of byte k // 8)."""

    __slots__ = ("_bytes", "_rng", "_seed", "block", "size")

    def __init__(self, seed: int, source: int, destination: int, block: int, size: int, key: bytes | None = None):
        self.block, self.size = block, int(size)
        self._seed = (seed, source, destination, block)
        self._rng: np.random.Generator | None = None  # made on first use
        self._bytes = bytearray()
        if key is not None:
            if 8 * len(key) < self.size:
                raise ValueError(f"block {block}: a key of {len(key)} bytes cannot give {self.size} bits")
            self._bytes = bytearray(key)

    def bits(self, offset: int, count: int) -> int:
        """Bits ``offset`` .. ``offset + count - 1`` as an integer (bit ``offset`` lowest)."""
        end = offset + count
        while 8 * len(self._bytes) < end:
            if self._rng is None:
                self._rng = pool_rng(*self._seed)
            self._bytes += self._rng.bytes(CHUNK_BYTES)
        first, last = offset // 8, (end + 7) // 8
        return (int.from_bytes(self._bytes[first:last], "little") >> (offset % 8)) & ((1 << count) - 1)


class PoolEmpty(Exception):
    """The pool holds fewer bits than a take asks for (nothing was taken)."""


class KeyPool:
    """The pool of link ``source``>``destination``.

    Parameters
    ----------
    source, destination : int
        The link.
    seed : int
        Run seed: with the link and the block it gives every bit.
    initial_bits : int
        Size of the pre-shared pool (bits).
    refills : iterator of Refill, optional
        The link's BB84 blocks in order of completion; none when omitted.
    """

    def __init__(self, source: int, destination: int, seed: int, initial_bits: int,
                 refills: Iterator[Refill] | None = None):
        if initial_bits < 0:
            raise ValueError(f"initial_bits must be >= 0, got {initial_bits}")
        self.source, self.destination, self.seed = source, destination, seed
        self._segments: deque[list] = deque()  # [BlockBits, next offset, end]: steps and tags take the oldest
        self.size = 0
        self.added = 0  # the pre-shared bits plus every block's net bits: size = added - taken
        self._append(0, initial_bits)
        self._refills = iter(refills or ())
        self._next: Refill | None = next(self._refills, None)
        self.refills: list[Refill] = []  # blocks taken in so far, aborted ones too
        self.ledger: list[Take] = []
        self.taken = 0  # by the steps (take); the tags are counted apart
        self.auth_tags = self.auth_bits = 0
        self.auth_forgery = 0.0
        self.message_key_bits = 0  # the GF(2^127 - 1) hash key of long messages' tags, taken with the first

    def _append(self, block: int, bits: int, key: bytes | None = None) -> None:
        if bits > 0:
            self._segments.append([BlockBits(self.seed, self.source, self.destination, block, bits, key), 0, bits])
            self.size += bits
            self.added += bits

    def advance(self, t: float, step: int = -1) -> None:
        """Take in every block that completes by simulated time ``t`` (s), in the draw of ``step`` (the step the
        ledger writes its tags' takes under).

        A block's tags are paid first, from the bits the pool holds before the block's own come in (the first
        block's from the pre-shared ones): a block whose tags the pool cannot pay cannot be authenticated, and is
        aborted with that reason, paying nothing and adding nothing."""
        while self._next is not None and self._next.time_s <= t:
            refill = self._next
            cost = self._auth_cost(refill)
            if cost > self.size:
                refill = replace(refill, bits=0, key=None, auth_tags=0, auth_bits=0, auth_forgery=0.0,
                                 reason=f"block {refill.block} aborted: its {refill.auth_tags} Wegman-Carter tags "
                                        f"need {cost} bits, the pool holds {self.size}: its messages "
                                        "cannot be authenticated")
            elif refill.auth_bits:
                if cost > refill.auth_bits:  # the first long message's tag: its field's hash key first
                    self._spend(MESSAGE_KEY_BITS, step, "message hash key")
                    self.message_key_bits = MESSAGE_KEY_BITS
                    self.added -= MESSAGE_KEY_BITS
                self._spend(refill.auth_bits, step, f"tags of block {refill.block}")
                self.auth_tags += refill.auth_tags
                self.auth_bits += refill.auth_bits
                self.auth_forgery += refill.auth_forgery
                self.added -= refill.auth_bits
            self.refills.append(refill)
            if refill.aborted:
                why = refill.reason or f"block {refill.block}: no key"
                log.warning(f"link {self.source}>{self.destination}: {why}; the pool takes no bits from it")
            else:
                self._append(refill.block, refill.bits, refill.key)
            self._next = next(self._refills, None)

    def _spend(self, bits: int, step: int, purpose: str) -> None:
        """Spend the oldest ``bits`` bits (the caller checked the pool holds them), as a step's take does, written in
        the ledger. Their values are not drawn: the block's messages are not simulated, only what their tags
        take."""
        need = bits
        while need:
            segment = self._segments[0]
            source, offset, end = segment
            n = min(need, end - offset)
            self.ledger.append(Take(step, purpose, source.block, offset, n))
            segment[1] = offset + n
            need -= n
            if segment[1] == end:
                self._segments.popleft()
        self.size -= bits

    def _auth_cost(self, refill: Refill) -> int:
        """What authenticating ``refill``'s messages takes from the pool (bits): its tags' pads, and with the
        first long message's tag (over GF(2^127 - 1)) that field's hash key."""
        if not refill.auth_bits:
            return 0
        key = not self.message_key_bits and any(is_long(n) for n in refill.messages)
        return refill.auth_bits + (MESSAGE_KEY_BITS if key else 0)

    @property
    def reserve(self) -> int:
        """Bits the steps leave in the pool (bits): what the tags of the next block's messages take (with the
        first, their hash key). Without it a pool the steps drained could never pay a block's tags again, and its
        link would stay dry for good."""
        return 0 if self._next is None else self._auth_cost(self._next)

    @property
    def available(self) -> int:
        """Bits a step may take (bits): the pool's size less the :attr:`reserve`, never below 0."""
        return max(0, self.size - self.reserve)

    def take(self, bits: int, step: int, purpose: str) -> int:
        """The next ``bits`` bits of the pool as an integer (first bit lowest), written in the ledger.

        Raises
        ------
        PoolEmpty
            When the pool holds fewer than ``bits`` bits beside its :attr:`reserve`; nothing is taken then.
        """
        if bits > self.available:
            reserved = f" ({self.reserve} of them kept for the next block's tags)" if self.reserve else ""
            raise PoolEmpty(f"link {self.source}>{self.destination}: {bits} bits asked, {self.size} held{reserved}")
        out, shift, need = 0, 0, bits
        while need:
            segment = self._segments[0]
            source, offset, end = segment
            n = min(need, end - offset)
            out |= source.bits(offset, n) << shift
            self.ledger.append(Take(step, purpose, source.block, offset, n))
            shift, need = shift + n, need - n
            segment[1] = offset + n
            if segment[1] == end:
                self._segments.popleft()
        self.size -= bits
        self.taken += bits
        return out

    def digest(self, through_step: int) -> tuple[int, str]:
        """:func:`ledger_digest` of this pool's ledger."""
        return ledger_digest(self.ledger, through_step)

    @property
    def bits_by_block(self) -> dict[int, int]:
        """Block -> bits taken from it so far (0: the pre-shared pool), by the steps and by the tags, for the blocks
        any bit was taken from."""
        out: dict[int, int] = {}
        for take in self.ledger:
            out[take.block] = out.get(take.block, 0) + take.bits
        return out

    @property
    def aborted(self) -> list[Refill]:
        """The blocks that added nothing, with their reasons."""
        return [r for r in self.refills if r.aborted]
