"""The paper's network-wide register: all n qubits in one 2^n-dimensional state.

A centralized reference for small n. The distributed scheme must reproduce it:
after a first-order step the reduced state of qubit i depends only on the jump
operators that touch i, i.e. on node i's local register.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .operators import embed, kron_all, mixture_of_unitaries_step, reduced_state, swap
from .register import check_first_order_step
from .states import rz


class NetworkRegister:
    """Product state of ``len(states)`` qubits with pinning rotations and edge swaps.

    Parameters
    ----------
    states : sequence of numpy.ndarray
        2x2 density matrices, qubit k is node k (0-based here).
    edges : sequence of (int, int)
        Undirected swap interactions between 0-based node indices.
    """

    def __init__(self, states: Sequence[np.ndarray], edges: Sequence[tuple[int, int]]):
        self.states = [np.asarray(s, dtype=complex) for s in states]
        self.edges = list(edges)
        self.n = len(self.states)

    def jump_operators(self, rotations: Mapping[int, float]) -> list[np.ndarray]:
        """C_i = Rz(rotations[i]) on every qubit i, then S_ij for every edge."""
        ops = [embed(rz(rotations[i]), i, self.n) for i in range(self.n)]
        ops += [swap(i, j, self.n) for i, j in self.edges]
        return ops

    def first_order_step(self, rotations: Mapping[int, float], dt: float) -> list[np.ndarray]:
        """One first-order step of the whole register; returns each qubit's reduced state."""
        ops = self.jump_operators(rotations)
        check_first_order_step(len(ops), dt)
        rho = mixture_of_unitaries_step(kron_all(self.states), ops, dt)
        return [reduced_state(rho, k, self.n) for k in range(self.n)]
