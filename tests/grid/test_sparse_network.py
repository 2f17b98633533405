"""The factorized network against the dense Kron reduction, and the Newton droop equilibrium."""

import numpy as np
import pytest

from qsdc_ros.grid.ac_plant import AcPlant
from qsdc_ros.grid.network import factorize_network, kron_reduce
from qsdc_ros.scenario import load_scenario


def random_network(rng, n_bus=40, n_src=30):
    bus_ids = list(range(1, n_bus + 1))
    source_bus = [int(b) for b in rng.integers(1, n_bus + 1, n_src)]
    y_src = 1 / (0.03 + 1j * rng.uniform(0.3, 0.8, n_src))
    y_src[::7] = 0.0  # disconnected sources
    lines = [(b, b % n_bus + 1, 1 / complex(rng.uniform(0.1, 0.5), rng.uniform(0.1, 0.8))) for b in bus_ids]
    lines += [(int(a), int(b), 1 / (0.4 + 0.3j)) for a, b in rng.integers(1, n_bus + 1, (10, 2)) if a != b]
    shunts = {int(b): complex(rng.uniform(0.005, 0.02), -rng.uniform(0.001, 0.01)) for b in rng.choice(bus_ids, 12)}
    return bus_ids, source_bus, y_src, lines, shunts


def test_factorized_network_equals_the_kron_reduction():
    rng = np.random.default_rng(5)
    inputs = random_network(rng)
    dense, sparse = kron_reduce(*inputs), factorize_network(*inputs)
    e = 220 * np.exp(1j * rng.uniform(-0.3, 0.3, len(inputs[1])))
    np.testing.assert_allclose(sparse.source_currents(e), dense.source_currents(e), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(sparse.bus_voltages(e), dense.bus_voltages(e), rtol=1e-12)
    np.testing.assert_allclose(sparse.y_red, dense.y_red, rtol=1e-10, atol=1e-12)
    assert np.all(sparse.source_currents(e)[::7] == 0)


@pytest.mark.slow
def test_large_rings_take_the_factorized_solver_and_agree_with_the_dense_one():
    spec = load_scenario("ac-ring", {"microgrids": "30"}).spec
    sparse, dense = AcPlant(spec, 0.01, 1), AcPlant(spec, 0.01, 1, dense=True)
    assert type(sparse.network()).__name__ == "FactorizedNetwork" and type(dense.network()).__name__ == "ReducedNetwork"
    for step in range(550):  # through the 10 % step at 5 s
        for plant in (sparse, dense):
            readings = plant.read(step)
            plant.apply(step, plant.u.copy(), np.zeros(len(plant.ids)), readings.connected)
    np.testing.assert_allclose(sparse.frequency(), dense.frequency(), rtol=0, atol=1e-11)
    np.testing.assert_allclose(sparse.pf, dense.pf, rtol=1e-10)
    b = sparse.power_balance()
    assert b["injected_w"] == pytest.approx(b["loads_w"] + b["losses_w"], rel=1e-10)


@pytest.mark.parametrize("m", [5, 500])
def test_newton_droop_equilibrium_shares_exactly(m):
    plant = AcPlant(load_scenario("ac-ring", {"microgrids": str(m)}).spec, 0.01, 1, secondary=False)
    share = plant.sharing()
    assert np.ptp(share) < 1e-12 * share.mean()  # every DER at one frequency: n_i P_i equal
    total = plant.power_balance()["injected_w"] / 1e3
    np.testing.assert_allclose(share, total / np.sum(1.0 / plant.droop), rtol=1e-10)  # and sum P_i = load + losses
    b = plant.power_balance()
    assert b["injected_w"] == pytest.approx(b["loads_w"] + b["losses_w"], rel=1e-10)
