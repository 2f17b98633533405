"""Intercept-resend: Eve measures the copies on a link and forwards states prepared from her outcomes.

Two attackers, both callables for the in-process engine's ``channel`` hook:

* ``measure`` (:class:`InterceptResend`): the first twin in sigma_x, the second
  in sigma_y (her best use of a pair for reading phi); she forwards |+-x> and
  |+-y> as her outcomes fell. The forwarded copies are unbiased (their mean
  Bloch vectors are the originals' x and y components) but each is a +-1
  extreme, and the twins of a pair are no longer identical: a swap test on
  them fails with probability (1 - tr(rho_1 rho_2)) / 2 (1/4 for |+-x> against
  |+-y>). A checked copy fails with probability (1 - x^2)/2, 3/8 on average
  over the data distribution.
* ``estimate`` (:class:`EstimateResend`): the smart variant. She measures both
  copies jointly with the optimal two-copy measurement for the data
  distribution (:func:`~qsdc_ros.security.estimation.optimal_povm`) and forwards
  two identical copies of her estimate: a swap test cannot see her, and a
  checked copy fails with probability 7/32, the least any measure-and-prepare
  attacker can reach.

Her outcomes (and which packets she takes, with ``fraction`` < 1) are drawn
from SHA-256 of (seed, step, source, destination), not from a running
generator: the same copy gets the same outcome whatever order the packets
reach her in, so an attacked ROS run equals the attacked in-process run.
"""

from __future__ import annotations

import hashlib
import struct

import numpy as np

from ..control.signals import TwinPair, identical_twins
from ..quantum.states import bloch_vector, qubit_state
from ..security.bb84 import BASIS_STATES, probability_of_zero
from ..security.bb84_messages import QubitBatch
from ..security.estimation import optimal_povm


def swap_test_failure(first: np.ndarray, second: np.ndarray) -> float:
    """Probability that a swap test on two copies reports 'different': (1 - tr(rho_1 rho_2)) / 2."""
    return float(0.5 * (1.0 - np.trace(first @ second).real))


def state_along(bloch: np.ndarray) -> np.ndarray:
    """The pure qubit whose Bloch vector points along ``bloch`` (a nonzero 3-vector)."""
    x, y, z = bloch / np.linalg.norm(bloch)
    return qubit_state(float(np.arccos(np.clip(z, -1.0, 1.0))), float(np.arctan2(y, x)))


class InterceptResend:
    """Eve on the chosen links, measuring each copy once (sigma_x, sigma_y) and forwarding the collapsed states.

    Parameters
    ----------
    links : set of (int, int), optional
        Directed links she sits on; all when None.
    seed : int
        Seed of her measurement outcomes and of her choice of packets.
    fraction : float
        Probability in (0, 1] that she takes a given packet (dimensionless); she forwards the others untouched.
    """

    name = "measure"

    def __init__(self, links=None, seed: int = 0, fraction: float = 1.0):
        if not 0.0 < fraction <= 1.0:
            raise ValueError(f"the attacked fraction of packets must lie in (0, 1], got {fraction}")
        self.links = set(links) if links is not None else None
        self.seed, self.fraction = int(seed), float(fraction)
        self.intercepted = 0
        self.detection: list[float] = []  # swap-test failure probability of each forwarded pair

    def uniforms(self, step: int, source: int, destination: int) -> tuple[float, float, float]:
        """Her three uniform draws in [0, 1) for the pair sent on ``source``>``destination`` at ``step``:
        one outcome per twin, and whether she takes the packet."""
        digest = hashlib.sha256(struct.pack("<qqqq", self.seed, step, source, destination)).digest()
        return tuple(w / 2.0 ** 64 for w in struct.unpack("<3Q", digest[:24]))

    @staticmethod
    def _collapse(rho: np.ndarray, axis: int, u: float) -> np.ndarray:
        b = bloch_vector(rho)[axis]
        outcome = 1.0 if u < 0.5 * (1 + b) else -1.0
        phi = (0.0 if outcome > 0 else np.pi) + (0.5 * np.pi if axis == 1 else 0.0)
        return qubit_state(0.5 * np.pi, phi)

    def resend(self, pair: TwinPair, u_first: float, u_second: float) -> TwinPair:
        """The pair she forwards for ``pair``, given her two uniforms."""
        return TwinPair(self._collapse(pair.first, 0, u_first), self._collapse(pair.second, 1, u_second))

    def __call__(self, step: int, source: int, destination: int, pair):
        if not isinstance(pair, TwinPair) or (self.links is not None and (source, destination) not in self.links):
            return pair
        u_first, u_second, u_take = self.uniforms(step, source, destination)
        if u_take >= self.fraction:
            return pair
        forwarded = self.resend(pair, u_first, u_second)
        self.intercepted += 1
        self.detection.append(swap_test_failure(forwarded.first, forwarded.second))
        return forwarded

    def summary(self, steps: int) -> dict:
        """Pairs intercepted, mean swap-test failure probability, and the chance a DER notices within one step."""
        p = float(np.mean(self.detection)) if self.detection else 0.0
        per_step = self.intercepted / max(1, steps)
        return {"attacker": self.name, "fraction": self.fraction, "pairs_intercepted": self.intercepted,
                "swap_test_failure_per_pair": p, "detected_within_one_step": 1.0 - (1.0 - p) ** per_step}


class EstimateResend(InterceptResend):
    """Eve measuring both copies with the optimal two-copy measurement and forwarding two copies of her estimate.

    Parameters as for :class:`InterceptResend`.
    """

    name = "estimate"

    def __init__(self, links=None, seed: int = 0, fraction: float = 1.0):
        super().__init__(links, seed, fraction)
        elements, guesses = optimal_povm()
        self._elements = elements.transpose(0, 2, 1).reshape(len(elements), 16)  # rows: vec(E_m^T), tr(E rho)
        self._guesses = [state_along(g) for g in guesses]

    def resend(self, pair: TwinPair, u_first: float, u_second: float) -> TwinPair:
        joint = (pair.first[:, None, :, None] * pair.second[None, :, None, :]).reshape(16)  # first (x) second
        probabilities = (self._elements @ joint).real
        outcome = int(np.searchsorted(np.cumsum(probabilities), u_first * probabilities.sum(), side="right"))
        return identical_twins(self._guesses[min(outcome, len(self._guesses) - 1)].copy())


#: attacker name -> class, as ``qsdc intercept --attacker`` takes them
ATTACKERS = {cls.name: cls for cls in (InterceptResend, EstimateResend)}


class Bb84InterceptResend:
    """Eve on the qubits of BB84 exchanges: each qubit measured in a random basis (Z or X) and resent as found.

    Where her basis is wrong (half the time) the receiver's sifted bit is random,
    so the QBER of an attacked link is 1/4.

    Parameters
    ----------
    links : set of (int, int), optional
        Directed links whose exchange she attacks; all when None.
    seed : int
        Seed of her bases and outcomes (per link and batch, so arrival order does not matter).
    """

    def __init__(self, links=None, seed: int = 0):
        self.links = set(links) if links is not None else None
        self.seed = int(seed)
        self.intercepted = 0

    def __call__(self, batch):
        if not isinstance(batch, QubitBatch) or (self.links is not None and tuple(batch.link) not in self.links):
            return batch
        rng = np.random.default_rng([self.seed, 0xE5E, *batch.link, batch.start])
        states = np.asarray(batch.states)
        bases = rng.integers(0, 2, len(states))
        bits = (rng.random(len(states)) >= probability_of_zero(states, bases)).astype(int)
        self.intercepted += len(states)
        return QubitBatch(batch.link, batch.start, BASIS_STATES[bases, bits])
