"""The DC plant: power balance, the analytic droop solution, disconnection."""

import numpy as np
import pytest

from qsdc_ros.control.signals import Command
from qsdc_ros.grid.dc_plant import DcPlant
from qsdc_ros.scenario import load_scenario


@pytest.fixture(scope="module")
def dc():
    return load_scenario("dc-microgrid")


def test_droop_only_steady_state_solves_the_circuit(dc):
    plant = DcPlant(dc.spec, 0.01, 1, secondary=False)
    p = dc.spec.params
    # independent check: nodal equations of the full circuit with V_i = V* - m_i I_i
    ids, buses = p.ids, p.bus_ids
    n, m = len(ids), len(buses)
    a = np.zeros((n + m, n + m))
    rhs = np.zeros(n + m)
    for k, i in enumerate(ids):  # unknowns: I_i (k < n), bus voltages (n + b)
        b = n + buses.index(p.der_bus[i])
        a[k, k] = p.droop[i] + p.resistance[i]   # V* - m I - R I = V_bus
        a[k, b] = 1.0
        rhs[k] = p.voltage
        a[b, k] -= 1.0                            # current into the bus
    for x, y, r in p.lines:
        bx, by = n + buses.index(x), n + buses.index(y)
        a[bx, bx] += 1 / r
        a[by, by] += 1 / r
        a[bx, by] -= 1 / r
        a[by, bx] -= 1 / r
    for b, r in p.loads.items():
        a[n + buses.index(b), n + buses.index(b)] += 1 / r
    sol = np.linalg.solve(a, rhs)
    np.testing.assert_allclose(plant.current, sol[:n], rtol=1e-10)
    np.testing.assert_allclose(plant.bus_voltages(), sol[n:], rtol=1e-12)


def test_power_balance_and_disconnection(dc):
    plant = DcPlant(dc.spec, 0.01, 1)
    for step in range(3000):  # past the 3 Ohm step (20 s) and DER 2 leaving (28 s)
        plant.measurements(step)
        plant.advance(step, {i: Command(step, i, float(plant.u[plant.index[i]]), 0.0) for i in plant.ids})
    b = plant.power_balance()
    assert b["injected_w"] == pytest.approx(b["loads_w"] + b["losses_w"], rel=1e-10)
    k = plant.index[2]
    assert not plant.connected[k] and plant.current[k] == 0.0
    assert plant.network().source_currents(plant.output_voltage())[k] == 0.0
