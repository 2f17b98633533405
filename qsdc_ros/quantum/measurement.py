"""Measurement of the twin qubits and the phase readouts of QSDC and QDC."""

from __future__ import annotations

import math

import numpy as np


def measure_expectation(rho: np.ndarray, axis: int, shots: int, rng: np.random.Generator | None) -> float:
    """Estimate <sigma_axis> of a qubit, exactly or from projective measurements.

    Parameters
    ----------
    rho : numpy.ndarray
        2x2 density matrix.
    axis : int
        0, 1, 2 for sigma_x, sigma_y, sigma_z.
    shots : int
        0 for the exact expectation; otherwise the number of single-copy projective
        measurements whose +-1 outcomes are averaged.
    rng : numpy.random.Generator
        Source of the sampled outcomes (unused when ``shots`` is 0).

    Returns
    -------
    float
        The (estimated) expectation value in [-1, 1] (dimensionless).
    """
    exact = min(1.0, max(-1.0, _component(rho, axis)))
    if shots == 0:
        return exact
    if shots < 0:
        raise ValueError(f"shots must be >= 0, got {shots}")
    if rng is None:
        raise ValueError("shot outcomes need a random generator (rng)")
    ups = rng.binomial(shots, 0.5 * (1.0 + exact))
    return (2.0 * ups - shots) / shots


def _component(rho: np.ndarray, axis: int) -> float:
    """<sigma_axis> of a 2x2 density matrix, without building the whole Bloch vector."""
    if axis == 0:
        return 2.0 * float(rho[1, 0].real)
    if axis == 1:
        return 2.0 * float(rho[1, 0].imag)
    return float((rho[0, 0] - rho[1, 1]).real)


def readout_qsdc(ex: float, ey: float) -> float:
    """QSDC phase readout atan2(<sigma_y>, <sigma_x>) (rad); blind to theta and to mixing."""
    return math.atan2(ey, ex)


def readout_qdc(ex: float, ey: float) -> float:
    """QDC phase readout arccos(<sigma_x>) (rad); right only for pure equator states."""
    del ey  # QDC uses a single axis
    return math.acos(min(1.0, max(-1.0, ex)))
