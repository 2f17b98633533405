"""Kron reduction against a direct nodal solve of the whole network."""

import numpy as np

from qsdc_ros.grid.network import kron_reduce


def nodal_solve(bus_ids, source_bus, y_src, lines, shunts, e):
    """Source currents by solving the full nodal equations with sources as voltage constraints."""
    n, m = len(source_bus), len(bus_ids)
    index = {b: k for k, b in enumerate(bus_ids)}
    y = np.zeros((n + m, n + m), dtype=complex)

    def branch(i, j, adm):
        y[i, i] += adm
        y[j, j] += adm
        y[i, j] -= adm
        y[j, i] -= adm

    for k, b in enumerate(source_bus):
        branch(k, n + index[b], y_src[k])
    for a, b, adm in lines:
        branch(n + index[a], n + index[b], adm)
    for b, adm in shunts.items():
        y[n + index[b], n + index[b]] += adm
    # bus rows: sum of currents = 0 given the source voltages
    v_bus = np.linalg.solve(y[n:, n:], -y[n:, :n] @ e)
    return y[:n, :n] @ e + y[:n, n:] @ v_bus, v_bus


def test_kron_reduction_matches_nodal_solution():
    rng = np.random.default_rng(1)
    bus_ids = [1, 2, 3, 4]
    source_bus = [1, 1, 2, 4, 3]
    y_src = 1 / (0.03 + 1j * rng.uniform(0.3, 0.8, 5))
    y_src[3] = 0.0  # a disconnected source
    lines = [(1, 2, 1 / (0.2 + 0.1j)), (2, 3, 1 / (0.3 + 0.5j)), (3, 4, 1 / (0.5 + 0.8j)), (4, 1, 1 / (0.4 + 0.2j))]
    shunts = {2: 0.01 - 0.004j, 4: 0.02 - 0.01j}
    e = 220 * np.exp(1j * rng.uniform(-0.2, 0.2, 5))
    net = kron_reduce(bus_ids, source_bus, y_src, lines, shunts)
    current, v_bus = nodal_solve(bus_ids, source_bus, y_src, lines, shunts, e)
    np.testing.assert_allclose(net.source_currents(e), current, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(net.bus_voltages(e), v_bus, rtol=1e-12)
    assert net.source_currents(e)[3] == 0  # disconnected: no current
    np.testing.assert_allclose(net.y_red, net.y_red.T, atol=1e-12)  # reciprocal network
