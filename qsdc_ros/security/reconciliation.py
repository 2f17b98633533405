"""Error correction of a sifted key: Cascade (parity passes, bisection, backtracking).

Pass p shuffles the key with a permutation both ends derive from a public
seed, cuts it into blocks of size k_p (k_1 ~ 0.73 / QBER, doubling each
pass) and the sender publishes every block's parity. The receiver bisects
each block whose parity differs from its own -- asking the parity of the first
half, then of the half that holds the error -- down to the single wrong bit,
and flips it. A flipped bit changes the parity of the block that holds it in
every earlier pass; those blocks now disagree and are bisected too
(Cascade's backtracking), which is what catches errors that came in pairs.
Every parity the sender discloses is counted: privacy amplification removes
those bits. Errors that survive (rare) are caught by a final 64-bit universal
hash; the exchange then aborts.
"""

from __future__ import annotations

import numpy as np

#: parity passes of error correction
PASSES = 4


def first_block_size(qber: float, n: int) -> int:
    """Block size of the first pass: 0.73 / QBER (Cascade's choice), at least 8 and at most ``n`` bits."""
    return int(min(max(n, 1), max(8, round(0.73 / max(qber, 1e-4)))))


def permutation(seed: int, n: int) -> np.ndarray:
    """The pass's shuffle of positions 0..n-1, the same at both ends for one ``seed``."""
    return np.random.default_rng(seed).permutation(n)


def block_parities(shuffled: np.ndarray, block: int) -> np.ndarray:
    """Parity (0/1) of each consecutive ``block`` of ``shuffled`` bits (the last block may be shorter)."""
    edges = np.arange(0, len(shuffled), block)
    return (np.add.reduceat(shuffled.astype(np.int64), edges) & 1).astype(np.uint8)


class Cascade:
    """The receiver's side: which spans to ask about, and the bits it flips.

    An open span is [pass, start, end, sender's parity] of a stretch of the
    pass's shuffled key where the receiver's parity differs from the sender's
    (an odd number of errors).

    Parameters
    ----------
    bits : numpy.ndarray
        The receiver's key (0/1, uint8); corrected in place.
    """

    def __init__(self, bits: np.ndarray):
        self.bits = bits
        self.passes: list[tuple[np.ndarray, np.ndarray, int, np.ndarray]] = []  # order, inverse, block, parities
        self.spans: list[list[int]] = []
        self.flipped = 0

    def start_pass(self, order: np.ndarray, block: int, parities: np.ndarray) -> None:
        """A new pass: the sender's block parities under ``order`` with blocks of ``block`` bits."""
        inverse = np.empty_like(order)
        inverse[order] = np.arange(len(order))
        self.passes.append((order, inverse, block, parities))
        k, n = len(self.passes) - 1, len(self.bits)
        mine = block_parities(self.bits[order], block)
        self.spans = [[k, int(b * block), int(min((b + 1) * block, n)), int(parities[b])]
                      for b in np.flatnonzero(mine != parities)]
        self._settle()

    def questions(self) -> list[list[int]]:
        """[pass, start, mid) halves whose sender parity the receiver asks next (empty: the pass is done)."""
        return [[k, s, (s + e) // 2] for k, s, e, _ in self.spans]

    def answers(self, parities: np.ndarray) -> None:
        """Take the sender's parities of the asked halves: keep the half holding the error of each span."""
        kept = []
        for (k, s, e, whole), theirs in zip(self.spans, parities, strict=True):
            m = (s + e) // 2
            if self._parity(k, s, m) != theirs:
                kept.append([k, s, m, int(theirs)])
            else:
                kept.append([k, m, e, int(whole ^ theirs)])
        self.spans = kept
        self._settle()

    def _parity(self, k: int, start: int, end: int) -> int:
        return int(self.bits[self.passes[k][0][start:end]].sum() & 1)

    def _settle(self) -> None:
        """Flip the bits that spans narrowed down to, and update what each flip unbalances: open spans holding
        the bit close when they now agree, blocks of other passes holding it open when they now disagree."""
        while any(e - s == 1 for _, s, e, _ in self.spans):
            k, s, _, _ = next(span for span in self.spans if span[2] - span[1] == 1)
            position = int(self.passes[k][0][s])
            self.bits[position] ^= 1
            self.flipped += 1
            touched = set()
            for span in list(self.spans):
                q, a, b, theirs = span
                if a <= self.passes[q][1][position] < b:
                    touched.add(q)
                    if self._parity(q, a, b) == theirs:
                        self.spans.remove(span)
            for q, (_order, inverse, block, parities) in enumerate(self.passes):
                if q in touched:
                    continue
                b = int(inverse[position]) // block
                start, end = b * block, min((b + 1) * block, len(self.bits))
                if self._parity(q, start, end) != parities[b]:
                    self.spans.append([q, start, end, int(parities[b])])
