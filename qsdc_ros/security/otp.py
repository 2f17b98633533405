"""The one-time-pad key mode (``key_mode = otp``): every key of a link's step taken once from its pool.

Per directed link i>j and step t, both ends take the same bits from the link's
:class:`~qsdc_ros.security.key_pool.KeyPool` (fields in this order, lowest bit first):

* ``check_bits`` = 10 bits (only when ``check_fraction`` > 0): the step is a check
  step when their value is below round(f 2^10), so the check fraction is f rounded
  to a multiple of 2^-10;
* ``theta_bits`` = 8 bits (idem): the check state's theta_c = pi (m + 1/2) / 2^8
  (unused on a data step; taken anyway, so that how many bits a step takes does not
  depend on whether it is a check step);
* ``phase_bits`` = b bits: the phase key k = 2 pi m / 2^b on a data step, the check
  state's phase phi_c = 2 pi m / 2^b on a check step;
* 61 bits: the pad of the step's Wegman-Carter packet tag (:mod:`.wegman_carter`),
  taken again when they spell p.

The phase alphabet. All n copies a link carries in one step (two twins, times the
shots, times the attempts per copy) carry the same key k. In the symmetric
subspace, |psi(theta, phi + k)>^(x n) = sum_w c_w(theta) e^(i w (phi + k)) |D_w>
(|D_w> the Dicke state of weight w), so element (w, w') of its density matrix goes
as e^(i (w - w') (phi + k)). Averaged over k uniform on the 2^b phases 2 pi m / 2^b,
it is multiplied by (1/2^b) sum_m e^(2 pi i m d / 2^b), d = w - w' in [-n, n],
which is 1 when 2^b divides d and 0 otherwise. For 2^b > n only d = 0 survives,
which carries no phi: the key-averaged state of the step's copies is the same for
every phi, exactly. So b = n.bit_length() bits (the least b with 2^b > n): 2 bits
for two copies, ceil(log2(2N + 1)) for N shots. A check state's phi_c is uniform on
the same phases, so its key-averaged state is a data state's with theta = theta_c;
the DER's own theta is drawn on the same grid of 2^8 values in this mode, so a
check step and a data step send the same average state.

A step the pool cannot cover is *starved*: nothing is taken, the sender sends
nothing on the link and the receiver leaves it out of that step.
"""

from __future__ import annotations

import hmac
import math
from typing import Callable, Iterable, Iterator, Mapping

from .key_pool import KeyPool, PoolEmpty, Refill
from .link_keys import LinkDraw
from .wegman_carter import KEY_BITS, PRIME, tag as wc_tag

CHECK_BITS = 10
THETA_BITS = 8
#: steps a stream keeps its draws for after it has moved past them (tags of late or replayed packets)
KEEP_STEPS = 256


def copies_per_step(shots: int, copy_attempts: int = 1) -> int:
    """Copies of the own state a link carries per step: two twins, times max(shots, 1), times the attempts."""
    return 2 * max(int(shots), 1) * max(int(copy_attempts), 1)


def phase_bits(copies: int) -> int:
    """The least b with 2^b > ``copies``: key bits that make the key average of ``copies`` copies phase-free."""
    if copies < 1:
        raise ValueError(f"a step carries at least one copy, got {copies}")
    return int(copies).bit_length()


def theta_on_grid(m: int) -> float:
    """The polar angle pi (m + 1/2) / 2^8 (rad) of grid point ``m`` in [0, 256)."""
    return math.pi * (m + 0.5) / (1 << THETA_BITS)


class OtpLayout:
    """How many bits a link's step takes, and what each field is for.

    Parameters
    ----------
    check_fraction : float
        f in [0, 1); rounded to a multiple of 2^-10 (0 only when f = 0).
    copies : int
        Copies per step on the link (:func:`copies_per_step`).
    """

    __slots__ = ("check_threshold", "check_bits", "theta_bits", "phase_bits", "pad_bits", "bits")

    def __init__(self, check_fraction: float, copies: int):
        if not 0.0 <= check_fraction < 1.0:
            raise ValueError(f"check_fraction must lie in [0, 1), got {check_fraction}")
        self.check_threshold = round(check_fraction * (1 << CHECK_BITS))
        if check_fraction and self.check_threshold == 0:
            raise ValueError(f"check_fraction {check_fraction:g} is below 2^-{CHECK_BITS}, the least the "
                             "one-time-pad mode draws")
        checks = check_fraction > 0.0
        self.check_bits = CHECK_BITS if checks else 0
        self.theta_bits = THETA_BITS if checks else 0
        self.phase_bits = phase_bits(copies)
        self.pad_bits = KEY_BITS
        self.bits = self.check_bits + self.theta_bits + self.phase_bits + self.pad_bits

    @property
    def check_fraction(self) -> float:
        """The check fraction this layout draws (dimensionless)."""
        return self.check_threshold / (1 << CHECK_BITS)

    def fields(self, value: int) -> tuple[bool, float, float, int]:
        """(check, theta_c, phase (rad), pad) of a step's ``bits`` bits read as ``value``."""
        check = theta_c = 0.0
        if self.check_bits:
            check = (value & ((1 << CHECK_BITS) - 1)) < self.check_threshold
            value >>= CHECK_BITS
            theta_c = theta_on_grid(value & ((1 << THETA_BITS) - 1))
            value >>= THETA_BITS
        phase = 2.0 * math.pi * (value & ((1 << self.phase_bits) - 1)) / (1 << self.phase_bits)
        return bool(check), theta_c, phase, value >> self.phase_bits


class OtpStream:
    """One end's view of link i>j in otp mode: a :class:`LinkDraw` per step, or None when the step is starved.

    Draws are made in step order from step 0 (a step no one asked for still takes its bits), so they depend on
    the step alone and both ends draw the same; a draw is kept :data:`KEEP_STEPS` steps.

    Parameters
    ----------
    pool : KeyPool
    layout : OtpLayout
    dt : float
        Control step (s): step t draws at simulated time t dt, after the blocks completed by then.
    """

    def __init__(self, pool: KeyPool, layout: OtpLayout, dt: float):
        self.pool, self.layout, self.dt = pool, layout, dt
        self.check_fraction = layout.check_fraction
        self.hash_key = self._uniform(-1, "hash key")
        if self.hash_key is None:
            raise ValueError(f"link {pool.source}>{pool.destination}: the pre-shared pool holds fewer than "
                             f"{KEY_BITS} bits, the Wegman-Carter hash key")
        self.next_step = 0
        self._draws: dict[int, tuple[LinkDraw, int] | None] = {}
        self.sizes: list[int] = []  # pool size at each step, its blocks taken in, before its draw (bits)
        self.starved: list[int] = []  # the starved steps

    def _uniform(self, step: int, purpose: str) -> int | None:
        """A uniform value in [0, p) from the pool (61 bits, again while they spell p); None when it runs dry."""
        while True:
            try:
                value = self.pool.take(KEY_BITS, step, purpose)
            except PoolEmpty:
                return None
            if value != PRIME:
                return value

    def _draw_next(self) -> None:
        step, layout = self.next_step, self.layout
        self.pool.advance(step * self.dt)
        self.sizes.append(self.pool.size)
        entry = None
        if self.pool.size >= layout.bits:
            value = self.pool.take(layout.bits, step, "step")
            check, theta_c, phase, pad = layout.fields(value)
            if pad == PRIME:
                pad = self._uniform(step, "pad")
            if pad is not None:
                draw = LinkDraw(check, theta_c, phase, 0.0) if check else LinkDraw(False, 0.0, 0.0, phase)
                entry = (draw, pad)
        if entry is None:
            self.starved.append(step)
        self._draws[step] = entry
        self._draws.pop(step - KEEP_STEPS, None)
        self.next_step = step + 1

    def _entry(self, step: int):
        while self.next_step <= step:
            self._draw_next()
        if step not in self._draws:
            raise KeyError(f"link {self.pool.source}>{self.pool.destination}: the keys of step {step} are gone "
                           f"(kept {KEEP_STEPS} steps)")
        return self._draws[step]

    def draw(self, step: int) -> LinkDraw | None:
        """The keys of ``step`` (phase key, or the check state), or None when the pool could not cover it."""
        entry = self._entry(step)
        return None if entry is None else entry[0]

    def pad(self, step: int) -> int | None:
        """The tag pad of ``step`` in [0, p), or None (starved, or older than :data:`KEEP_STEPS`). Asking for a
        step ahead draws the pool up to it: whoever asks bounds how far (the DER node: its packets' lead)."""
        if step < 0 or step <= self.next_step - KEEP_STEPS:
            return None
        entry = self._entry(step)
        return None if entry is None else entry[1]

    def tag(self, step: int, data: bytes) -> bytes | None:
        """The Wegman-Carter tag of ``data`` sent at ``step``, or None when the step has no pad."""
        pad = self.pad(step)
        return None if pad is None else wc_tag(self.hash_key, pad, data)


class OtpLinkKeys:
    """The otp keys of one DER's links: a pool and a stream per directed link, built on first use.

    It answers what :class:`~qsdc_ros.security.link_keys.LinkKeys` answers the keyed controller (``usable``,
    ``refused``, ``stream``); every link of the graph is usable (a starved step is left out step by step).

    Parameters
    ----------
    links : iterable of (int, int)
        The directed links (source, destination).
    seed : int
        Run seed of the pools' bits.
    initial_bits : int
        Pre-shared bits per link.
    refills : callable
        ``refills(source, destination)`` -> iterator of :class:`Refill` in completion order.
    copies : int
        Copies per step on a link (:func:`copies_per_step`).
    dt : float
        Control step (s).
    check_fraction : float
        f of every link (the controller asks for the same).
    """

    origin = "the one-time-pad pools"

    def __init__(self, links: Iterable[tuple[int, int]], seed: int, initial_bits: int,
                 refills: Callable[[int, int], Iterator[Refill]], copies: int, dt: float,
                 check_fraction: float = 0.0):
        self.links = frozenset(links)
        self.seed, self.initial_bits, self.refills, self.copies, self.dt = seed, initial_bits, refills, copies, dt
        self.layout = OtpLayout(check_fraction, copies)
        self.refused: Mapping[tuple[int, int], str] = {}
        self.streams: dict[tuple[int, int], OtpStream] = {}

    def usable(self, source: int, destination: int) -> bool:
        """True for a link of the graph."""
        return (source, destination) in self.links

    def stream(self, source: int, destination: int, check_fraction: float | None = None) -> OtpStream:
        """Link ``source``>``destination``'s stream (one per link: the controller and the tags share it)."""
        if check_fraction is not None and round(check_fraction * (1 << CHECK_BITS)) != self.layout.check_threshold:
            raise ValueError(f"these pools draw check_fraction {self.layout.check_fraction:g}, not {check_fraction:g}")
        link = (source, destination)
        if link not in self.streams:
            if link not in self.links:
                raise KeyError(f"link {source}>{destination} has no key pool: not a link of the graph")
            pool = KeyPool(source, destination, self.seed, self.initial_bits, self.refills(source, destination))
            self.streams[link] = OtpStream(pool, self.layout, self.dt)
        return self.streams[link]

    def tag_keystore(self) -> "WegmanCarterTags":
        """What signs and checks the packet tags of these links."""
        return WegmanCarterTags(self)


class WegmanCarterTags:
    """Packet tags of a DER's links, with the interface of :class:`~qsdc_ros.security.keystore.Keystore`
    (``tag``, ``verify``) plus the step whose pad a tag uses."""

    per_step = True

    def __init__(self, keys: OtpLinkKeys):
        self.keys = keys

    def tag(self, source: int, destination: int, data: bytes, step: int) -> bytes:
        """The tag of ``data`` on link source>destination at ``step``; KeyError when the step has no pad."""
        out = self.keys.stream(source, destination).tag(step, data)
        if out is None:
            raise KeyError(f"link {source}>{destination} has no key bits for step {step}")
        return out

    def verify(self, source: int, destination: int, data: bytes, tag: bytes, step: int) -> bool:
        """True when ``tag`` is the tag of ``data`` at ``step`` (KeyError when the step has no pad)."""
        return hmac.compare_digest(self.tag(source, destination, data, step), bytes(tag))
