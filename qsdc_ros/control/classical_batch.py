"""The classical baselines of all DERs at once, as arrays: DAPI and droop only (see :mod:`qsdc_ros.control.dapi`).

Same arithmetic as the per-DER controllers, operation for operation, so a batched
run equals a per-DER run bit for bit.
"""

from __future__ import annotations

import numpy as np

from ..grid.base import Readings
from .neighbour_table import NeighbourTable


class DapiBatch:
    """DAPI of every DER: k_i dOmega_i/dt = -(f_i - f*) - sum_j (Omega_i - Omega_j), explicit Euler per step.

    Parameters
    ----------
    omega0 : numpy.ndarray
        Initial Omega_i (Hz).
    gain : float
        k_i (s).
    nominal : float
        f* (Hz).
    """

    telemetry = None
    warnings: tuple = ()

    def __init__(self, omega0: np.ndarray, gain: float, nominal: float):
        if gain <= 0:
            raise ValueError(f"DAPI gain must be > 0 s, got {gain}")
        self.omega, self.gain, self.nominal = np.array(omega0, dtype=float), gain, nominal

    def step(self, readings: Readings, table: NeighbourTable, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Secondary command Omega_i (Hz) and phase (NaN) of every DER; only the connected ones
        (``readings.connected``) step, on their local frequency ``readings.local_value`` (Hz)."""
        consensus = table.sum_differences(self.omega)
        new = self.omega + dt / self.gain * (-(readings.local_value - self.nominal) - consensus)
        self.omega = np.where(readings.connected, new, self.omega)
        return self.omega.copy(), np.full(len(self.omega), np.nan)


class DroopBatch:
    """No secondary control: u_i = 0 for every DER."""

    telemetry = None
    warnings: tuple = ()

    def __init__(self, n: int):
        self.n = n

    def step(self, readings: Readings, table: NeighbourTable, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Zero commands (plant units) and NaN phases."""
        return np.zeros(self.n), np.full(self.n, np.nan)
