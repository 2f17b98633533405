"""One end's draws of a directed link in the one-time-pad mode: per step, its keys and its tag pad, or starved.

Every step takes :attr:`~qsdc_ros.otp.layout.OtpLayout.bits` bits from the link's
pool, in step order from step 0, whether or not a packet is sent: what a step takes
depends on the step alone, so both ends draw the same. A step the pool cannot
cover is *starved*: nothing is taken, the sender sends nothing on the link and the
receiver leaves it out of that step.
"""

from __future__ import annotations

from ..security.link_keys import LinkDraw
from .layout import OtpLayout
from .pool import KeyPool, PoolEmpty
from .wegman_carter import KEY_BITS, PRIME
from .wegman_carter import tag as wc_tag

#: steps a stream keeps its draws for after it has moved past them (tags of late or replayed packets)
KEEP_STEPS = 256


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
        hash_key = self._uniform(-1, "hash key")
        if hash_key is None:
            raise ValueError(f"link {pool.source}>{pool.destination}: the pre-shared pool holds fewer than "
                             f"{KEY_BITS} bits, the Wegman-Carter hash key")
        self.hash_key = hash_key
        self.next_step = 0
        self.keep_steps = KEEP_STEPS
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
        step = self.next_step
        self.pool.advance(step * self.dt, step)
        self.sizes.append(self.pool.size)
        self._settle(step, self._own_entry(step))

    def _own_entry(self, step: int) -> tuple[LinkDraw, int] | None:
        """Step ``step``'s draw and pad from this link's own pool, or None when it cannot pay them."""
        if self.pool.available < self.layout.bits:
            return None
        return self.entry_of(self.pool.take(self.layout.bits, step, "step"), lambda: self._uniform(step, "pad"))

    def entry_of(self, value: int, retake) -> tuple[LinkDraw, int] | None:
        """(draw, pad) of a step's bits read as ``value``; ``retake()`` gives the pad again when it spells p
        (None: no bits for it)."""
        check, theta_c, phase, pad = self.layout.fields(value)
        if pad == PRIME:
            pad = retake()
        if pad is None:
            return None
        return (LinkDraw(check, theta_c, phase, 0.0) if check else LinkDraw(False, 0.0, 0.0, phase)), pad

    def _settle(self, step: int, entry: tuple[LinkDraw, int] | None) -> None:
        """Keep step ``step``'s entry (None: starved) and move on to the next step."""
        if entry is None:
            self.starved.append(step)
        self._draws[step] = entry
        self._draws.pop(step - self.keep_steps, None)
        self.next_step = step + 1

    def _entry(self, step: int):
        while self.next_step <= step:
            self._draw_next()
        if step not in self._draws:
            raise KeyError(f"link {self.pool.source}>{self.pool.destination}: the keys of step {step} are gone "
                           f"(kept {self.keep_steps} steps)")
        return self._draws[step]

    def draw(self, step: int) -> LinkDraw | None:
        """The keys of ``step`` (phase key, or the check state), or None when the pool could not cover it."""
        entry = self._entry(step)
        return None if entry is None else entry[0]

    def pad(self, step: int) -> int | None:
        """The tag pad of ``step`` in [0, p), or None (starved, or older than :data:`KEEP_STEPS`). Asking for a
        step ahead draws the pool up to it: whoever asks bounds how far (the DER node: its packets' lead)."""
        if step < 0 or step <= self.next_step - self.keep_steps:
            return None
        entry = self._entry(step)
        return None if entry is None else entry[1]

    def tag(self, step: int, data: bytes) -> bytes | None:
        """The Wegman-Carter tag of ``data`` sent at ``step``, or None when the step has no pad."""
        pad = self.pad(step)
        return None if pad is None else wc_tag(self.hash_key, pad, data)
