"""Electrical networks of sources behind impedances, reduced to the sources (Kron reduction).

Shared by the AC (complex admittances, per-phase phasors) and DC (real
conductances) plants. Sources are the DERs' internal voltages E_i; each is
tied to its bus by a branch admittance y_i (0 while disconnected); buses carry
lines and shunt (load) admittances. Eliminating the buses gives

    Y_red = D - D A Y_BB^{-1} A^T D,   D = diag(y),  I = Y_red E,
    V_bus = Y_BB^{-1} A^T D E,         Y_BB = Y_lines + Y_shunt + A^T D A,

with A[i, b] = 1 when source i sits at bus b.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import numpy as np

from ..scenario.graph import is_connected


def check_electrically_connected(section, bus_ids, branches) -> None:
    """Refuse a parameter file whose buses do not form one network."""
    if not is_connected(bus_ids, branches):
        raise section.error("lines", "the buses do not form one connected network")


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
