"""A link's pool filled by a key manager (``key_source = etsi014``): batches of delivered keys, each usable from
an agreed step.

With a key manager (ETSI GS QKD 014, docs/kme.md) a DER does not model its links: the sender of link i>j asks
its KME for keys, the receiver fetches the same keys by their IDs, and both put them into their pool of the link
in the same order. A *batch* (the keys of one request) enters the pool at its *first step*, which the two ends
agree on before either may draw that step (:mod:`qsdc_ros.ros.nodes.der_kme`): so the two pools hold the same
bits at every step and take them in the same order, as the model's pools do. The keys' bits follow one another
in the pool as the KME gave them (bit k of a key is bit k % 8 of its byte k // 8). A KME serves its keys after
its links paid their own authentication, so these pools charge no BB84 tags (no :attr:`~.pool.KeyPool.reserve`).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from .pool import KeyPool, Refill


@dataclass(frozen=True)
class Batch:
    """The keys of one key manager request, in order.

    Attributes
    ----------
    seq : int
        Its number on its link, from 0 (a batch refused at either end is delivered at neither: numbers may
        miss).
    first_step : int
        The first step that may draw its bits (-1: from the start, the Wegman-Carter hash key included).
    keys : tuple of (str, bytes)
        (key_ID, key) in the order the KME gave them.
    """

    seq: int
    first_step: int
    keys: tuple[tuple[str, bytes], ...]

    @property
    def bits(self) -> int:
        """Its key bits (bits)."""
        return sum(8 * len(key) for _, key in self.keys)


class DeliveredPool(KeyPool):
    """The pool of link ``source``>``destination`` as a key manager fills it: empty until its first batch.

    Parameters
    ----------
    source, destination : int
        The link.
    dt : float
        Control step (s): the times written in :attr:`refills` (a batch's first step times dt).
    """

    def __init__(self, source: int, destination: int, dt: float):
        super().__init__(source, destination, seed=0, initial_bits=0)
        self.dt = dt
        self.waiting: deque[Batch] = deque()  # delivered, in seq order, not yet taken in
        self.delivered = 0  # batches handed to the pool
        self.last_seq = -1
        self.keys_taken_in = 0

    def deliver(self, batch: Batch) -> None:
        """Hand the pool its next batch (batches come in seq order, a refused one missing; a step takes it in
        from its first step)."""
        if batch.seq <= self.last_seq:
            raise ValueError(f"link {self.source}>{self.destination}: batch {batch.seq} delivered after batch "
                             f"{self.last_seq}")
        self.waiting.append(batch)
        self.delivered += 1
        self.last_seq = batch.seq
        if batch.first_step < 0:
            self.advance(0.0, -1)

    def advance(self, t: float, step: int = -1) -> None:
        """Take in, in seq order, the batches whose first step is at most ``step`` (``t`` is not used: the batches
        are agreed by step)."""
        while self.waiting and self.waiting[0].first_step <= step:
            batch = self.waiting.popleft()
            for _, key in batch.keys:
                self.keys_taken_in += 1
                bits = 8 * len(key)
                self._append(self.keys_taken_in, bits, key)
                self.refills.append(Refill(self.keys_taken_in, max(batch.first_step, 0) * self.dt, bits, key=key))

    def dry_step(self, next_step: int, step_bits: int, first_bits: int = 0) -> int:
        """The first step from ``next_step`` on that this pool cannot pay ``step_bits`` bits with what it holds and
        the batches waiting (each from its first step), after ``first_bits`` bits taken first (the hash key)."""
        held, step = self.size - first_bits, next_step
        for batch in self.waiting:
            step = next_step + max(held, 0) // step_bits if held >= 0 else next_step
            if step < batch.first_step:
                return step
            held += batch.bits
        return next_step + max(held, 0) // step_bits if held >= 0 else next_step

    @property
    def ahead(self) -> int:
        """Bits delivered that no step has taken yet (bits): the pool's and its waiting batches'."""
        return self.size + sum(b.bits for b in self.waiting)
