"""The data qubits of QSDC on a lossy link: which twin copies arrive, and as what state.

Each copy a DER sends is one photon (a single-photon source: QSDC's twins carry the
state itself, so there are no decoys here). On a link of transmittance eta it is
detected (stored) with probability eta; independently, the receiver's detector fires
without a photon with the dark-count probability Y0.

What the receiver knows. It holds each copy in a heralded quantum memory: a herald
says that *something* was stored, either the photon (probability eta) or, on a dark
count without the photon (probability (1 - eta) Y0), nothing of the sender's state.
The receiver cannot tell the two apart, so a heralded copy is the mixture

    rho_herald = w M(rho) + (1 - w) I/2,    w = eta / (eta + (1 - eta) Y0),

with M the misalignment channel: depolarizing with probability 2 e_det (every basis
then errs with probability e_det, the e_det of the key-rate model, and of today's
channel noise p = 2 e_det). A copy without a herald is known to be missing.

What the register does with a missing copy. It leaves it out: the twin register of
that step has one copy fewer (the swap with that neighbour is not applied), as when
the neighbour is silent today. A neighbour none of whose copies arrived in a step is
silent for that step. The two twins of a pair arrive independently; each register
(sigma_x, sigma_y) takes the copies it got.

Exact expectation. The first-order register step is linear in its copies, and a
missing copy contributes exactly what a copy equal to the own qubit would (the swap
of two equal qubits does nothing), so the expectation over arrivals is the register
with each copy replaced by :func:`expected_copy`, p rho_herald + (1 - p) rho_own,
p = P(herald). The exact integrator is not linear in the set of copies; its
expectation is the mixture over :func:`arrival_patterns`.

Shots. With ``shots = N`` the N repetitions of a step each see their own arrivals:
:func:`sample_pair` draws them from :func:`arrival_rng` (seed, link, step), the same
stream in every engine and process; :func:`pattern_counts` groups the repetitions by
which copies they hold, so that each pattern is evolved once.

Transmittance 1 without dark counts gives today's channel bit for bit: every copy
arrives, nothing is drawn, and the state is ``depolarizing(rho, 2 e_det)`` itself.
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..quantum.channel import depolarizing, depolarizing_batch
from .model import LinkModel

#: tag of the arrival streams
ARRIVAL_STREAM = 0xA441


@dataclass(frozen=True)
class CopyArrival:
    """How one twin copy crosses a link.

    Attributes
    ----------
    probability : float
        P(herald) = eta + (1 - eta) Y0 per copy (dimensionless).
    photon_fraction : float
        w = P(the photon | herald) (dimensionless); 1 without dark counts.
    misalignment : float
        e_det (dimensionless): the stored photon is depolarized with probability 2 e_det.
    """

    probability: float
    photon_fraction: float
    misalignment: float

    @property
    def certain(self) -> bool:
        """True when every copy arrives (nothing to draw)."""
        return self.probability == 1.0

    def state(self, rho: np.ndarray) -> np.ndarray:
        """The 2x2 density matrix the receiver holds given a herald for a copy sent as ``rho``."""
        return depolarizing(depolarizing(rho, 2.0 * self.misalignment), 1.0 - self.photon_fraction)

    def states(self, stack: np.ndarray) -> np.ndarray:
        """:meth:`state` of an (n, 2, 2) stack of density matrices."""
        return depolarizing_batch(depolarizing_batch(stack, 2.0 * self.misalignment), 1.0 - self.photon_fraction)


def copy_arrival(model: LinkModel, attempts: int = 1) -> CopyArrival:
    """The arrival of a single-photon copy on ``model`` (afterpulses do not herald a stored photon: ignored).

    With ``attempts`` > 1 the sender prepares the copy that many times in the step (no feedback needed) and
    the receiver keeps the first heralded one: P(herald) = 1 - (1 - p1)^attempts with p1 the probability per
    attempt; the kept copy is the photon with the same fraction as one attempt's herald. Every attempt is a
    copy of the same state on the fiber: what the fiber loses, an eavesdropper may keep.
    """
    if attempts < 1:
        raise ValueError(f"attempts must be >= 1, got {attempts}")
    eta, dark = model.transmittance, model.dark_count
    once = eta + (1.0 - eta) * dark
    probability = once if attempts == 1 else -math.expm1(attempts * math.log1p(-once)) if once < 1.0 else 1.0
    return CopyArrival(probability, eta / once if once > 0.0 else 1.0, model.misalignment)


def expected_copy(own: np.ndarray, rho: np.ndarray, arrival: CopyArrival) -> np.ndarray:
    """p rho_herald + (1 - p) ``own``: the copy whose first-order register step is the expectation over arrivals."""
    if arrival.certain:
        return arrival.state(rho)
    p = arrival.probability
    return p * arrival.state(rho) + (1.0 - p) * np.asarray(own)


def arrival_rng(seed: int, source: int, destination: int, step: int) -> np.random.Generator:
    """The stream of the arrivals of link ``source``>``destination`` at ``step`` in a run with ``seed``."""
    return np.random.default_rng([seed, ARRIVAL_STREAM, source, destination, step])


@dataclass(frozen=True)
class PairArrivals:
    """Which copies of one pair arrived, per repetition of the step.

    Attributes
    ----------
    first, second : numpy.ndarray
        (shots,) booleans: the sigma_x copy, the sigma_y copy arrived.
    """

    first: np.ndarray
    second: np.ndarray

    @property
    def silent(self) -> bool:
        """True when no copy arrived in any repetition: the neighbour is silent for this step."""
        return not (self.first.any() or self.second.any())


def sample_pair(arrival: CopyArrival, shots: int, rng: np.random.Generator | None) -> PairArrivals:
    """The heralds of both copies in each of ``shots`` repetitions (``rng`` unused, and may be None, when certain)."""
    if shots < 1:
        raise ValueError(f"shots must be >= 1, got {shots}")
    if arrival.certain:
        everything = np.ones(shots, dtype=bool)
        return PairArrivals(everything, everything)
    if rng is None:
        raise ValueError("lossy arrivals need a random generator (rng)")
    heralds = rng.random((2, shots)) < arrival.probability
    return PairArrivals(heralds[0], heralds[1])


def pattern_counts(masks: np.ndarray) -> Counter:
    """Repetitions per arrival pattern: ``masks`` is (shots, d) booleans over d neighbours' copies of one register;
    the result maps each pattern (a tuple of d booleans) to how many repetitions had it."""
    return Counter(map(tuple, np.asarray(masks, dtype=bool).tolist()))


def arrival_patterns(probabilities: Sequence[float]) -> list[tuple[tuple[bool, ...], float]]:
    """Every pattern of d independent arrivals with its probability (2^d of them; those of probability 0 left out)."""
    out = []
    for pattern in itertools.product((True, False), repeat=len(probabilities)):
        weight = float(np.prod([p if got else 1.0 - p for got, p in zip(pattern, probabilities, strict=True)]))
        if weight > 0.0:
            out.append((pattern, weight))
    return out
