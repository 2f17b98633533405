"""The local quantum register of one DER: its own qubit and the neighbours' copies.

Register layout: position 0 is the DER's own qubit, positions 1..d the copies
received from its d neighbours (in the order given). Jump operators, all
unitary and at unit rate: C = Rz(pinner - phi) on position 0, and the swap
S_0j of position 0 with each copy j. The Lindbladian is
L(rho) = sum_k (U_k rho U_k^H - rho), K = d + 1 jump operators.

The register starts every step as a product state (every qubit is freshly
prepared). Each jump operator maps product states to product states (a swap
permutes factors, C rotates factor 0), so the one-qubit marginals obey a closed
linear equation; the hot path propagates just those d+1 marginals instead of
the 2^(d+1)-dimensional density matrix. :meth:`LocalRegister.dense_state` and
:meth:`LocalRegister.jump_operators` give the dense picture for checks.
"""

from __future__ import annotations

import cmath
from collections.abc import Sequence

import numpy as np
from scipy.linalg import expm

from .operators import embed, kron_all, swap
from .states import rz

INTEGRATORS = ("first-order", "exact")


class StepTooLargeError(ValueError):
    """The first-order step would not be completely positive (K * dt > 1)."""


def check_first_order_step(jump_count: int, dt: float) -> None:
    """Refuse a first-order step that is not CPTP.

    Parameters
    ----------
    jump_count : int
        Number K of unit-rate unitary jump operators.
    dt : float
        Step length (s).

    Raises
    ------
    StepTooLargeError
        When K * dt > 1: the first-order map (1 - K dt) rho + dt sum U rho U^H has a
        negative weight and is no longer a quantum channel.
    """
    if jump_count * dt > 1.0:
        raise StepTooLargeError(
            f"first-order Lindblad step is CPTP only while K*dt <= 1, but K = {jump_count} jump "
            f"operators and dt = {dt:g} s give {jump_count * dt:g}; use dt <= {1.0 / jump_count:g} s "
            f"or the exact integrator (--set integrator=exact)")


class LocalRegister:
    """Own qubit plus received neighbour copies, as a product state.

    Parameters
    ----------
    own : numpy.ndarray
        2x2 density matrix of the DER's own qubit.
    copies : sequence of numpy.ndarray
        2x2 density matrices received from the neighbours.
    """

    def __init__(self, own: np.ndarray, copies: Sequence[np.ndarray]):
        self.own = np.asarray(own, dtype=complex)
        self.copies = [c if isinstance(c, np.ndarray) else np.asarray(c, dtype=complex) for c in copies]

    @property
    def jump_count(self) -> int:
        """Number K of jump operators: one pinning rotation plus one swap per copy."""
        return 1 + len(self.copies)

    @property
    def n_qubits(self) -> int:
        """Qubits in the register: the own qubit and one per received neighbour copy."""
        return 1 + len(self.copies)

    def evolve(self, rotation: float, dt: float, integrator: str = "first-order") -> np.ndarray:
        """Evolve the register for one step and return the own qubit's reduced state.

        Parameters
        ----------
        rotation : float
            Angle of the pinning rotation Rz, pinner - phi (rad).
        dt : float
            Step length (s); the jump rates are 1 per second.
        integrator : {"first-order", "exact"}
            ``first-order``: rho + dt L(rho), the paper's step, allowed while K dt <= 1.
            ``exact``: exp(dt L) rho.

        Returns
        -------
        numpy.ndarray
            2x2 reduced density matrix of position 0 after the step.
        """
        if integrator == "first-order":
            check_first_order_step(self.jump_count, dt)
            return self._first_order(rotation, dt)
        if integrator == "exact":
            return self._exact(rotation, dt)
        raise ValueError(f"unknown integrator {integrator!r}; choose one of {INTEGRATORS}")

    def _first_order(self, rotation: float, dt: float) -> np.ndarray:
        # Hot path: (1 - K dt) rho_0 + dt Rz rho_0 Rz^H + dt sum_j rho_j, in Python scalars
        # (numpy's per-call overhead dominates on 2x2 matrices).
        (a00, a01), (a10, a11) = self.own.tolist()
        s00 = s01 = s10 = s11 = 0j
        for copy in self.copies:
            (c00, c01), (c10, c11) = copy.tolist()
            s00 += c00
            s01 += c01
            s10 += c10
            s11 += c11
        k = len(self.copies) + 1
        keep = 1.0 - (k - 1) * dt   # identity weight plus the diagonal part of Rz
        phase = cmath.exp(-1j * rotation)
        w = 1.0 - k * dt
        return np.array([[keep * a00 + dt * s00, (w + dt * phase) * a01 + dt * s01],
                         [(w + dt * phase.conjugate()) * a10 + dt * s10, keep * a11 + dt * s11]])

    def _exact(self, rotation: float, dt: float) -> np.ndarray:
        # Per matrix element (a, b) the marginals v = (m_0[a,b], ..., m_d[a,b]) obey
        # v' = G v with G[0,0] = p - K, G[0,j] = G[j,0] = 1, G[j,j] = -1, where
        # p = 1 on the diagonal and e^{-i rotation} on (0, 1): Rz only multiplies
        # entries by phases and swaps only move whole factors.
        d = len(self.copies)
        k = self.jump_count
        stack = np.stack([self.own, *self.copies])  # (d+1, 2, 2)
        gen = -np.eye(d + 1, dtype=complex)
        gen[0, 1:] = 1.0
        gen[1:, 0] = 1.0
        out = np.empty((2, 2), dtype=complex)
        gen[0, 0] = 1.0 - k
        row = expm(dt * gen)[0]
        out[0, 0] = row @ stack[:, 0, 0]
        out[1, 1] = row @ stack[:, 1, 1]
        gen[0, 0] = np.exp(-1j * rotation) - k
        row = expm(dt * gen)[0]
        out[0, 1] = row @ stack[:, 0, 1]
        out[1, 0] = np.conj(row) @ stack[:, 1, 0]  # expm(conj G) = conj(expm G)
        return out

    # --- dense picture, for checks and reference solvers -------------------
    def dense_state(self) -> np.ndarray:
        """The register's full 2^(d+1)-dimensional density matrix (own qubit leftmost)."""
        return kron_all([self.own, *self.copies])

    def jump_operators(self, rotation: float) -> list[np.ndarray]:
        """Dense unitary jump operators: Rz(rotation) on position 0, then S_0j for j = 1..d."""
        n = self.n_qubits
        return [embed(rz(rotation), 0, n)] + [swap(0, j, n) for j in range(1, n)]
