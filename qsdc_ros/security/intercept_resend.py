"""Intercept-resend: Eve measures every copy on a link once and forwards the state it collapsed to.

Her best use of a twin pair is the tomographic one: the first twin in sigma_x,
the second in sigma_y. She forwards |+-x> and |+-y> according to her outcomes.
The forwarded copies are unbiased (their mean Bloch vectors are the originals'
x and y components) but each is a +-1 extreme instead of a small vector, so the
receivers' registers get noise; and the twins of a pair are no longer identical,
which a receiver can test: a swap test on the two twins of a pair fails with
probability (1 - tr(rho_1 rho_2)) / 2 (1/4 for |+-x> against |+-y>), while
honest twins never fail it.

Her outcomes are drawn from SHA-256 of (seed, step, source, destination), not
from a running generator: the same copy gets the same outcome whatever order
the packets reach her in, so an attacked ROS run (where arrival order varies)
equals the attacked in-process run with the same seed.
"""

from __future__ import annotations

import hashlib
import struct

import numpy as np

from ..control.signals import TwinPair
from ..quantum.states import bloch_vector, qubit_state


def swap_test_failure(first: np.ndarray, second: np.ndarray) -> float:
    """Probability that a swap test on two copies reports 'different': (1 - tr(rho_1 rho_2)) / 2."""
    return float(0.5 * (1.0 - np.trace(first @ second).real))


class InterceptResend:
    """The channel as Eve leaves it: a callable for the in-process engine's ``channel`` hook.

    Parameters
    ----------
    links : set of (int, int), optional
        Directed links she sits on; all when None.
    seed : int
        Seed of her measurement outcomes.
    """

    def __init__(self, links=None, seed: int = 0):
        self.links = set(links) if links is not None else None
        self.seed = int(seed)
        self.intercepted = 0
        self.detection = []  # swap-test failure probability of each forwarded pair

    def uniforms(self, step: int, source: int, destination: int) -> tuple[float, float]:
        """Her two uniform draws in [0, 1) for the pair sent on ``source``>``destination`` at ``step``."""
        digest = hashlib.sha256(struct.pack("<qqqq", self.seed, step, source, destination)).digest()
        return (int.from_bytes(digest[:8], "little") / 2.0 ** 64, int.from_bytes(digest[8:16], "little") / 2.0 ** 64)

    @staticmethod
    def _collapse(rho: np.ndarray, axis: int, u: float) -> np.ndarray:
        b = bloch_vector(rho)[axis]
        outcome = 1.0 if u < 0.5 * (1 + b) else -1.0
        phi = (0.0 if outcome > 0 else np.pi) + (0.5 * np.pi if axis == 1 else 0.0)
        return qubit_state(0.5 * np.pi, phi)

    def __call__(self, step: int, source: int, destination: int, pair):
        if not isinstance(pair, TwinPair) or (self.links is not None and (source, destination) not in self.links):
            return pair
        u_first, u_second = self.uniforms(step, source, destination)
        forwarded = TwinPair(self._collapse(pair.first, 0, u_first), self._collapse(pair.second, 1, u_second))
        self.intercepted += 1
        self.detection.append(swap_test_failure(forwarded.first, forwarded.second))
        return forwarded

    def summary(self, steps: int) -> dict:
        """Pairs intercepted, mean swap-test failure probability, and the chance a DER notices within one step."""
        p = float(np.mean(self.detection)) if self.detection else 0.0
        per_step = self.intercepted / max(1, steps)
        return {"pairs_intercepted": self.intercepted, "swap_test_failure_per_pair": p,
                "detected_within_one_step": 1.0 - (1.0 - p) ** per_step}
