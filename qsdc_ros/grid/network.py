"""Electrical networks of sources behind impedances, solved for the source currents.

Shared by the AC (complex admittances, per-phase phasors) and DC (real
conductances) plants. Sources are the DERs' internal voltages E_i; each is
tied to its bus by a branch admittance y_i (0 while disconnected); buses carry
lines and shunt (load) admittances. Eliminating the buses gives

    Y_red = D - D A Y_BB^{-1} A^T D,   D = diag(y),  I = Y_red E,
    V_bus = Y_BB^{-1} A^T D E,         Y_BB = Y_lines + Y_shunt + A^T D A,

with A[i, b] = 1 when source i sits at bus b.

Two equivalent solvers: :func:`kron_reduce` forms the dense Y_red (n x n),
cheapest per solve for the paper's 15 DERs; :func:`factorize_network` keeps Y_BB
sparse, factorizes it once (SuperLU) and solves V_bus = Y_BB^{-1} A^T D E per
call, I = D (E - A V_bus): O(buses) per solve instead of O(n^2), and no dense
m x n solve at set-up (1500 DERs: 18 ms to factorize against seconds to reduce).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu


@dataclass
class ReducedNetwork:
    """Y_red (sources x sources) and the map from source voltages to bus voltages."""

    y_red: np.ndarray
    bus_map: np.ndarray

    def source_currents(self, e: np.ndarray) -> np.ndarray:
        """Currents (A) injected by the sources at source voltages ``e`` (V)."""
        return self.y_red @ e

    def bus_voltages(self, e: np.ndarray) -> np.ndarray:
        """Voltages (V) of every bus at source voltages ``e`` (V)."""
        return self.bus_map @ e


def kron_reduce(bus_ids: Sequence[int], source_bus: Sequence[int], source_admittance: np.ndarray,
                lines: Iterable[tuple[int, int, complex]], shunts: Mapping[int, complex]) -> ReducedNetwork:
    """Kron-reduce a network onto its sources.

    Parameters
    ----------
    bus_ids : sequence of int
        Bus ids; row/column order of the bus matrices.
    source_bus : sequence of int
        Bus id of each source, in source order.
    source_admittance : numpy.ndarray
        Branch admittance y_i of each source to its bus (S); 0 disconnects it.
    lines : iterable of (bus a, bus b, admittance in S)
    shunts : mapping of bus id to shunt admittance (S)
    """
    index = {b: k for k, b in enumerate(bus_ids)}
    y = np.asarray(source_admittance)
    dtype = np.result_type(y.dtype, *(np.asarray(v).dtype for _, _, v in lines), float)
    m, n = len(bus_ids), len(source_bus)
    ybb = np.zeros((m, m), dtype=dtype)
    for a, b, adm in lines:
        i, j = index[a], index[b]
        ybb[i, i] += adm
        ybb[j, j] += adm
        ybb[i, j] -= adm
        ybb[j, i] -= adm
    for bus, adm in shunts.items():
        ybb[index[bus], index[bus]] += adm
    incidence = np.zeros((n, m))
    for k, bus in enumerate(source_bus):
        incidence[k, index[bus]] = 1.0
    ybb += incidence.T @ np.diag(y) @ incidence
    rhs = incidence.T @ np.diag(y)  # (m, n)
    bus_map = np.linalg.solve(ybb, rhs)
    y_red = np.diag(y) - np.diag(y) @ incidence @ bus_map
    return ReducedNetwork(y_red, bus_map)


class FactorizedNetwork:
    """The network of :func:`kron_reduce`, solved through a sparse LU factorization of Y_BB.

    Same interface as :class:`ReducedNetwork`: :meth:`source_currents`, :meth:`bus_voltages`,
    and :attr:`y_red` (dense, formed on first use; for checks only).

    Attributes
    ----------
    ybb : scipy.sparse.csc_matrix
        Y_BB (S), buses x buses, in ``bus_ids`` order.
    source_admittance : numpy.ndarray
        y_i (S) of each source.
    source_bus_index : numpy.ndarray
        Row of Y_BB of each source's bus.
    """

    def __init__(self, ybb: sp.csc_matrix, source_admittance: np.ndarray, source_bus_index: np.ndarray):
        self.ybb, self.source_admittance, self.source_bus_index = ybb, source_admittance, source_bus_index
        n, m = len(source_admittance), ybb.shape[0]
        self._inject = sp.csr_matrix((source_admittance, (source_bus_index, np.arange(n))), shape=(m, n))
        self._lu = splu(ybb.tocsc())
        self._y_red: np.ndarray | None = None

    def bus_voltages(self, e: np.ndarray) -> np.ndarray:
        """Voltages (V) of every bus at source voltages ``e`` (V)."""
        return self._lu.solve(self._inject @ e)

    def source_currents(self, e: np.ndarray) -> np.ndarray:
        """Currents (A) injected by the sources at source voltages ``e`` (V)."""
        return self.source_admittance * (e - self.bus_voltages(e)[self.source_bus_index])

    @property
    def y_red(self) -> np.ndarray:
        """The dense Kron-reduced matrix (S), n x n: one solve per source (slow for large n; checks only)."""
        if self._y_red is None:
            self._y_red = np.column_stack([self.source_currents(col) for col in np.eye(len(self.source_admittance))])
        return self._y_red


def factorize_network(bus_ids: Sequence[int], source_bus: Sequence[int], source_admittance: np.ndarray,
                      lines: Iterable[tuple[int, int, complex]], shunts: Mapping[int, complex]) -> FactorizedNetwork:
    """The network of :func:`kron_reduce` (same parameters), kept sparse and LU-factorized once."""
    index = {b: k for k, b in enumerate(bus_ids)}
    y = np.asarray(source_admittance)
    lines = list(lines)
    dtype = np.result_type(y.dtype, *(np.asarray(v).dtype for _, _, v in lines), float)
    m = len(bus_ids)
    src = np.array([index[b] for b in source_bus], dtype=int)
    a = np.array([index[x] for x, _, _ in lines], dtype=int)
    b = np.array([index[x] for _, x, _ in lines], dtype=int)
    adm = np.array([v for _, _, v in lines], dtype=dtype)
    shunt_rows = np.array([index[bus] for bus in shunts], dtype=int)
    shunt_values = np.array(list(shunts.values()), dtype=dtype)
    rows = np.concatenate([a, b, a, b, shunt_rows, src])
    cols = np.concatenate([a, b, b, a, shunt_rows, src])
    vals = np.concatenate([adm, adm, -adm, -adm, shunt_values, y.astype(dtype)])
    ybb = sp.csc_matrix((vals, (rows, cols)), shape=(m, m))  # duplicates are summed
    return FactorizedNetwork(ybb, y.astype(dtype), src)
