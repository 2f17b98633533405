"""One DER's twin registers over lossy links: the step when copies may not arrive.

Each received copy arrived with its link's herald probability p (heralded copies are
already the state the receiver holds: misalignment and dark counts applied, see
:mod:`qsdc_ros.link.arrivals`); an unheralded copy is left out of the register.

- Exact expectations (``shots = 0``), first-order step: linear in its copies, and a
  missing copy acts as a copy equal to the own qubit, so each copy is replaced by
  p rho + (1 - p) rho_own and the register evolves once.
- Exact expectations, exact integrator: the mixture over the 2^d arrival patterns.
- ``shots = N``: the N repetitions of the step each see their own arrivals (drawn per
  link from its seeded stream); repetitions with the same pattern are evolved once and
  measured with their share of the shots.

A neighbour none of whose copies arrived in any repetition is silent for the step.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..link.arrivals import PairArrivals, arrival_patterns, pattern_counts
from ..quantum.measurement import measure_expectation
from ..quantum.register import LocalRegister
from ..quantum.states import depolarize
from .signals import TwinPair


@dataclass(frozen=True)
class LossyReadout:
    """What one lossy step measured.

    Attributes
    ----------
    ex, ey : float
        <sigma_x> of the first twin register, <sigma_y> of the second (dimensionless; estimated with shots).
    rho_x : numpy.ndarray
        The first register's own qubit after the step (2x2), averaged over the arrivals (the telemetry's).
    silent : tuple of int
        Indices (into the pairs given) of the neighbours none of whose copies arrived.
    """

    ex: float
    ey: float
    rho_x: np.ndarray
    silent: tuple[int, ...]


def _evolve(own: np.ndarray, copies: Sequence[np.ndarray], rotation: float, dt: float, integrator: str,
            purity: float) -> np.ndarray:
    rho = LocalRegister(own, copies).evolve(rotation, dt, integrator)
    return depolarize(rho, purity) if purity < 1.0 else rho


def expected_register(own: np.ndarray, copies: Sequence[np.ndarray], probabilities: Sequence[float],
                      rotation: float, dt: float, integrator: str, purity: float = 1.0) -> np.ndarray:
    """The own qubit after the step, in expectation over which copies arrived.

    Parameters
    ----------
    own : numpy.ndarray
        2x2 own qubit.
    copies : sequence of numpy.ndarray
        The heralded copies (2x2 each), one per neighbour.
    probabilities : sequence of float
        P(herald) of each copy (dimensionless).
    rotation, dt, integrator, purity
        As :meth:`~qsdc_ros.quantum.register.LocalRegister.evolve` (rad, s) and the mixing fault's purity.
    """
    if integrator == "first-order":
        mixed = [p * c + (1.0 - p) * own for c, p in zip(copies, probabilities, strict=True)]
        return _evolve(own, mixed, rotation, dt, integrator, purity)
    out = np.zeros((2, 2), dtype=complex)
    for pattern, weight in arrival_patterns(probabilities):
        present = [c for c, got in zip(copies, pattern, strict=True) if got]
        out += weight * _evolve(own, present, rotation, dt, integrator, purity)
    return out


def _sampled(own: np.ndarray, copies: Sequence[np.ndarray], masks: np.ndarray, axis: int, rotation: float, dt: float,
             integrator: str, purity: float, rng: np.random.Generator | None) -> tuple[float, np.ndarray]:
    """(estimate of <sigma_axis>, averaged state) of one twin register, its repetitions grouped by pattern."""
    shots = masks.shape[0]
    estimate, state = 0.0, np.zeros((2, 2), dtype=complex)
    for pattern, count in sorted(pattern_counts(masks).items(), reverse=True):
        rho = _evolve(own, [c for c, got in zip(copies, pattern, strict=True) if got], rotation, dt, integrator, purity)
        estimate += count * measure_expectation(rho, axis, count, rng)
        state += count * rho
    return estimate / shots, state / shots


def lossy_readout(own: TwinPair, pairs: Sequence[TwinPair], probabilities: Sequence[float],
                  arrivals: Sequence[PairArrivals] | None, rotation: float, dt: float, integrator: str,
                  purity: float, shots: int, rng: np.random.Generator | None) -> LossyReadout:
    """Both twin registers of a step over lossy links, measured.

    Parameters
    ----------
    own : TwinPair
        The DER's own twins.
    pairs : sequence of TwinPair
        The heralded pairs of the neighbours, in the register's order.
    probabilities : sequence of float
        P(herald) per copy of each pair (dimensionless).
    arrivals : sequence of PairArrivals or None
        With ``shots`` > 0: which copies of each pair arrived in each repetition; None for exact expectations.
    rotation, dt, integrator, purity
        The step's pinning rotation (rad), length (s), integrator and mixing purity.
    shots : int
        0 for exact expectations.
    rng : numpy.random.Generator or None
        The DER's stream, for the shot outcomes.
    """
    if shots == 0:
        rho_x = expected_register(own.first, [p.first for p in pairs], probabilities, rotation, dt, integrator,
                                  purity)
        identical = own.second is own.first and all(p.second is p.first for p in pairs)
        rho_y = rho_x if identical else expected_register(own.second, [p.second for p in pairs], probabilities,
                                                          rotation, dt, integrator, purity)
        return LossyReadout(measure_expectation(rho_x, 0, 0, None), measure_expectation(rho_y, 1, 0, None),
                            rho_x, ())
    if arrivals is None:
        raise ValueError("sampled shots (shots > 0) need the pairs' arrivals")
    first = np.stack([a.first for a in arrivals], axis=1) if pairs else np.zeros((shots, 0), dtype=bool)
    second = np.stack([a.second for a in arrivals], axis=1) if pairs else np.zeros((shots, 0), dtype=bool)
    ex, rho_x = _sampled(own.first, [p.first for p in pairs], first, 0, rotation, dt, integrator, purity, rng)
    ey, _ = _sampled(own.second, [p.second for p in pairs], second, 1, rotation, dt, integrator, purity, rng)
    return LossyReadout(ex, ey, rho_x, tuple(k for k, a in enumerate(arrivals) if a.silent))
