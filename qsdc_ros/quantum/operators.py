"""Dense operators on registers of n qubits (qubit 0 is the leftmost tensor factor).

These build the full 2^n-dimensional picture used as a reference: the
network-wide register of the paper and the dense form of a local register.
The per-step hot path does not use them (see :mod:`qsdc_ros.quantum.register`).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import reduce

import numpy as np

from .states import IDENTITY


def kron_all(factors: Sequence[np.ndarray]) -> np.ndarray:
    """Kronecker product of ``factors`` in order (factor 0 leftmost)."""
    return reduce(np.kron, factors)


def embed(op: np.ndarray, position: int, n_qubits: int) -> np.ndarray:
    """The single-qubit operator ``op`` acting on qubit ``position`` of ``n_qubits``."""
    return kron_all([op if k == position else IDENTITY for k in range(n_qubits)])


def swap(i: int, j: int, n_qubits: int) -> np.ndarray:
    """Permutation matrix exchanging qubits ``i`` and ``j`` of an ``n_qubits`` register."""
    dim = 2 ** n_qubits
    out = np.zeros((dim, dim), dtype=complex)
    for basis in range(dim):
        bits = [(basis >> (n_qubits - 1 - k)) & 1 for k in range(n_qubits)]
        bits[i], bits[j] = bits[j], bits[i]
        image = sum(b << (n_qubits - 1 - k) for k, b in enumerate(bits))
        out[image, basis] = 1.0
    return out


def reduced_state(rho: np.ndarray, position: int, n_qubits: int) -> np.ndarray:
    """Partial trace of ``rho`` over every qubit but ``position``: a 2x2 density matrix."""
    tensor = rho.reshape([2] * (2 * n_qubits))
    ket_axes = list(range(n_qubits))
    # trace out every qubit except `position`
    labels_ket = [chr(97 + k) for k in ket_axes]
    labels_bra = [chr(97 + k) if k != position else "z" for k in ket_axes]
    expr = "".join(labels_ket) + "".join(labels_bra) + "->" + labels_ket[position] + "z"
    return np.einsum(expr, tensor)


def mixture_of_unitaries_step(rho: np.ndarray, unitaries: Sequence[np.ndarray], dt: float) -> np.ndarray:
    """One first-order Lindblad step with unit-rate unitary jumps.

    rho' = rho + dt * sum_k (U_k rho U_k^H - rho) = (1 - K dt) rho + dt sum_k U_k rho U_k^H.
    """
    out = (1.0 - len(unitaries) * dt) * rho
    for u in unitaries:
        out = out + dt * (u @ rho @ u.conj().T)
    return out
