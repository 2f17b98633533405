"""The quantum secondary controller of one DER: QSDC (random theta) and QDC (equator).

One step, given the plant's measurement and the twin pairs of the connected
neighbours:

1. the pinner is ``pinner_gain * sharing_signal`` (k n_i P_i, c m_i I_i, or the
   target phase itself);
2. each twin register (own twin plus the neighbours' twins) evolves for dt with
   Rz(pinner - phi) and the swaps;
3. the mixing fault, if any, depolarizes the own qubit;
4. sigma_x is measured on one twin, sigma_y on the other; QSDC reads
   phi = atan2(<y>, <x>), QDC phi = arccos(<x>);
5. the command is ``phi / pinner_gain``.

The pair the DER sends at the next step is prepared from that phi with a fresh
theta (QSDC) or theta = pi/2 (QDC).
"""

from __future__ import annotations

import logging
import math
from typing import Mapping

import numpy as np

from ..quantum.measurement import measure_expectation, readout_qdc, readout_qsdc
from ..quantum.register import LocalRegister
from ..quantum.states import depolarize, qubit_state
from .phase_key import network_phase_key
from .signals import Command, Measurement, Telemetry, TwinPair

MODES = ("qsdc", "qdc", "qsdc-keyed")

log = logging.getLogger(__name__)


def der_rng(seed: int, der_id: int) -> np.random.Generator:
    """The random stream of DER ``der_id`` in a run with ``seed``; the same in every engine."""
    return np.random.default_rng([seed, der_id])


class QuantumController:
    """Per-DER QSDC/QDC controller that owns its quantum register and random stream.

    Parameters
    ----------
    der_id : int
        1-based DER id.
    mode : {"qsdc", "qdc", "qsdc-keyed"}
        QSDC draws theta uniformly in (0, pi) each step and reads atan2; QDC uses
        theta = pi/2 and arccos; qsdc-keyed is QSDC with every phase on the channel
        shifted by the secret network key k_t (:mod:`qsdc_ros.control.phase_key`).
    phase0 : float
        Initial phase phi_i(0) (rad).
    seed : int
        Run seed; the DER's stream is :func:`der_rng` (seed, der_id).
    pinner_gain : float
        Scale from the plant's sharing signal to the pinner: k (rad/Hz), c (rad/V), or 1.
    shots : int
        Shots per twin measurement; 0 for exact expectations.
    integrator : {"first-order", "exact"}
        Lindblad step of the register.
    theta0 : float, optional
        Polar angle (rad) of the first prepared pair (QSDC); random when omitted.
    check_pinner_range : bool
        Warn once (logged, and kept in :attr:`warnings`) when the pinner leaves
        [0, pi/2), the range the gain k or c was chosen for (microgrid scenarios;
        0 is allowed: a DER that just rejoined carries no current yet).
    """

    def __init__(self, der_id: int, mode: str, phase0: float, seed: int, pinner_gain: float = 1.0,
                 shots: int = 0, integrator: str = "first-order", theta0: float | None = None,
                 check_pinner_range: bool = False, key_seed: int | None = None):
        if mode not in MODES:
            raise ValueError(f"unknown quantum controller mode {mode!r}; choose one of {MODES}")
        if pinner_gain <= 0:
            raise ValueError(f"pinner_gain must be > 0, got {pinner_gain}")
        self.der_id, self.mode, self.phase = der_id, mode, float(phase0)
        self.pinner_gain, self.shots, self.integrator = pinner_gain, shots, integrator
        self.rng = der_rng(seed, der_id)
        self._theta0 = theta0
        self._prepared: tuple[int, TwinPair] | None = None
        self.telemetry: Telemetry | None = None
        self.warnings: list[str] = []
        self.check_pinner_range = check_pinner_range
        if mode == "qsdc-keyed" and key_seed is None:
            raise ValueError("the keyed mode needs a key_seed (the pre-shared secret)")
        self.key_seed = key_seed

    def _key(self, step: int) -> float:
        return network_phase_key(self.key_seed, step) if self.mode == "qsdc-keyed" else 0.0

    def _draw_theta(self) -> float:
        if self.mode == "qdc":
            return 0.5 * np.pi
        if self._theta0 is not None:
            theta, self._theta0 = self._theta0, None
            return theta
        theta = 0.0
        while theta == 0.0:  # open interval (0, pi)
            theta = self.rng.uniform(0.0, np.pi)
        return theta

    def outgoing(self, step: int) -> TwinPair:
        """The twin pair this DER sends to every neighbour at ``step`` (prepared once per step)."""
        if self._prepared is None or self._prepared[0] != step:
            state = qubit_state(self._draw_theta(), self.phase + self._key(step))
            state.flags.writeable = False  # both twins share one read-only array
            self._prepared = (step, TwinPair(state, state))
        return self._prepared[1]

    def update(self, measurement: Measurement, received: Mapping[int, TwinPair], dt: float) -> Command:
        """Run one control step; ``received`` maps neighbour id -> its pair for this step.

        Only the neighbours listed in ``measurement.neighbors`` are used, in that order.
        """
        own = self.outgoing(measurement.step)
        pinner = self.pinner_gain * measurement.sharing_signal
        if self.check_pinner_range and not self.warnings and not 0.0 <= pinner < 0.5 * np.pi:
            self.warnings.append(f"DER {self.der_id}: pinner {pinner:.3f} rad left (0, pi/2) at t = "
                                 f"{measurement.t:.3f} s: outside the range the gain {self.pinner_gain:g} was chosen for")
            log.warning(self.warnings[-1])
        rotation = pinner - self.phase
        missing = [j for j in measurement.neighbors if j not in received]
        if missing:
            raise KeyError(f"DER {self.der_id} step {measurement.step}: no pair from neighbours {missing}")
        pairs = [received[j] for j in measurement.neighbors]
        rho_x = LocalRegister(own.first, [p.first for p in pairs]).evolve(rotation, dt, self.integrator)
        if own.second is own.first and all(p.second is p.first for p in pairs):
            rho_y = rho_x  # identical twin registers evolve identically (in-process: shared arrays)
        else:
            rho_y = LocalRegister(own.second, [p.second for p in pairs]).evolve(rotation, dt, self.integrator)
        if measurement.mixing_purity < 1.0:
            rho_x = depolarize(rho_x, measurement.mixing_purity)
            rho_y = depolarize(rho_y, measurement.mixing_purity)
        ex = measure_expectation(rho_x, 0, self.shots, self.rng)
        ey = measure_expectation(rho_y, 1, self.shots, self.rng)
        if self.mode == "qdc":
            self.phase = readout_qdc(ex, ey)
        elif self.mode == "qsdc":
            self.phase = readout_qsdc(ex, ey)
        else:  # keyed: the register held phi + k everywhere; take the key off again
            self.phase = math.remainder(readout_qsdc(ex, ey) - self._key(measurement.step), 2.0 * math.pi)
        (r00, _), (r10, r11) = rho_x.tolist()
        self.telemetry = Telemetry(measurement.step, self.der_id, self.phase, pinner,
                                   (2.0 * r10.real, 2.0 * r10.imag, (r00 - r11).real))
        return Command(measurement.step, self.der_id, self.phase / self.pinner_gain, self.phase)
