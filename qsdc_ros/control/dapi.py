"""The classical baselines: DAPI (Simpson-Porco et al., IEEE TIE 2015) and primary droop only."""

from __future__ import annotations

import math
from collections.abc import Mapping

from .signals import Command, Measurement


class DapiController:
    """Distributed-averaging proportional-integral secondary control of one DER.

    k_i dOmega_i/dt = -(f_i - f*) - sum_j a_ij (Omega_i - Omega_j), unit weights a_ij,
    integrated with explicit Euler over each step; the command is u_i = Omega_i.
    Neighbours exchange Omega in the clear.

    Parameters
    ----------
    der_id : int
    omega0 : float
        Initial Omega_i (Hz).
    gain : float
        k_i (s).
    nominal : float
        Nominal frequency f* (Hz).
    """

    def __init__(self, der_id: int, omega0: float, gain: float, nominal: float):
        if gain <= 0:
            raise ValueError(f"DAPI gain must be > 0 s, got {gain}")
        self.der_id, self.omega, self.gain, self.nominal = der_id, float(omega0), gain, nominal
        self.telemetry = None

    def outgoing(self, step: int, destination: int | None = None) -> float:
        """Omega_i (Hz), sent to every neighbour."""
        return self.omega

    def update(self, measurement: Measurement, received: Mapping[int, float], dt: float) -> Command:
        consensus = sum(self.omega - received[j] for j in measurement.neighbors)
        self.omega += dt / self.gain * (-(measurement.local_value - self.nominal) - consensus)
        return Command(measurement.step, self.der_id, self.omega, math.nan)


class DroopOnly:
    """No secondary control (u_i = 0): the reference every secondary controller is judged against."""

    def __init__(self, der_id: int):
        self.der_id = der_id
        self.telemetry = None

    def outgoing(self, step: int, destination: int | None = None) -> None:
        """Nothing: droop alone sends nothing."""
        return None

    def update(self, measurement: Measurement, received: Mapping, dt: float) -> Command:
        return Command(measurement.step, self.der_id, 0.0, math.nan)
