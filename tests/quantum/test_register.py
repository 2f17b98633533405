"""The local register against the full network register and against qutip.mesolve."""

import numpy as np
import pytest
import qutip

from qsdc_ros.quantum.network import NetworkRegister
from qsdc_ros.quantum.operators import mixture_of_unitaries_step, reduced_state
from qsdc_ros.quantum.register import LocalRegister, StepTooLargeError

from helpers import random_qubit

GRAPHS = {
    2: [[(0, 1)]],
    3: [[(0, 1), (1, 2)], [(0, 1), (1, 2), (0, 2)]],
    4: [[(0, 1), (1, 2), (2, 3)], [(0, 1), (0, 2), (0, 3)], [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)]],
}


@pytest.mark.parametrize("n", [2, 3, 4])
@pytest.mark.parametrize("mixed", [False, True])
def test_local_step_equals_network_step_reduced_state(n, mixed, rng):
    dt = 0.02
    for edges in GRAPHS[n]:
        for _trial in range(5):
            states = [random_qubit(rng, mixed) for _ in range(n)]
            rotations = {i: rng.uniform(-np.pi, np.pi) for i in range(n)}
            network = NetworkRegister(states, edges).first_order_step(rotations, dt)
            for i in range(n):
                nbrs = sorted({b for a, b in edges if a == i} | {a for a, b in edges if b == i})
                local = LocalRegister(states[i], [states[j] for j in nbrs]).evolve(rotations[i], dt)
                np.testing.assert_allclose(local, network[i], atol=1e-12, rtol=0)


def test_fast_path_equals_dense_local_register(rng):
    for d in (1, 2, 3, 4):
        reg = LocalRegister(random_qubit(rng, True), [random_qubit(rng, True) for _ in range(d)])
        rot, dt = rng.uniform(-3, 3), 0.05
        dense = mixture_of_unitaries_step(reg.dense_state(), reg.jump_operators(rot), dt)
        np.testing.assert_allclose(reg.evolve(rot, dt), reduced_state(dense, 0, 1 + d), atol=1e-14)


def _mesolve_own(reg: LocalRegister, rotation: float, dt: float) -> np.ndarray:
    n = reg.n_qubits
    dims = [[2] * n, [2] * n]
    c_ops = [qutip.Qobj(u, dims=dims) for u in reg.jump_operators(rotation)]
    result = qutip.mesolve(qutip.qzero(dims[0]), qutip.Qobj(reg.dense_state(), dims=dims), [0.0, dt], c_ops,
                           options={"atol": 1e-14, "rtol": 1e-13, "nsteps": 100000, "store_final_state": True})
    return result.final_state.ptrace(0).full()


def test_first_order_step_error_against_mesolve_is_second_order(rng):
    reg = LocalRegister(random_qubit(rng, False), [random_qubit(rng, False) for _ in range(3)])
    rotation = 0.8
    errors = []
    for dt in (0.04, 0.02):
        errors.append(np.max(np.abs(reg.evolve(rotation, dt) - _mesolve_own(reg, rotation, dt))))
    # O(dt^2): halving dt cuts the error about 4x, and it is small against dt^2 itself
    assert errors[0] < 2 * 0.04 ** 2 * 4 ** 2  # K^2 dt^2 / 2 bound with K = 4
    assert 3.5 < errors[0] / errors[1] < 4.5


@pytest.mark.parametrize("dt", [0.01, 0.2, 1.0])
def test_exact_step_matches_mesolve(rng, dt):
    reg = LocalRegister(random_qubit(rng, True), [random_qubit(rng, True) for _ in range(3)])
    rotation = -1.3
    np.testing.assert_allclose(reg.evolve(rotation, dt, "exact"), _mesolve_own(reg, rotation, dt), atol=1e-8)


def test_exact_step_is_a_valid_state_for_any_step(rng):
    reg = LocalRegister(random_qubit(rng, True), [random_qubit(rng, True) for _ in range(4)])
    for dt in (0.001, 0.5, 3.0, 50.0):
        rho = reg.evolve(0.4, dt, "exact")
        assert np.trace(rho).real == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(rho, rho.conj().T, atol=1e-13)
        assert np.linalg.eigvalsh(rho).min() > -1e-12


def test_first_order_step_beyond_cptp_bound_is_refused(rng):
    reg = LocalRegister(random_qubit(rng, False), [random_qubit(rng, False) for _ in range(3)])
    reg.evolve(0.1, 0.25)  # K dt = 1 exactly: still a channel
    with pytest.raises(StepTooLargeError, match=r"K\*dt <= 1.*K = 4.*dt = 0.3"):
        reg.evolve(0.1, 0.3)
    with pytest.raises(ValueError, match="unknown integrator"):
        reg.evolve(0.1, 0.01, "rk4")


def test_network_register_refuses_too_large_step(rng):
    net = NetworkRegister([random_qubit(rng, False) for _ in range(3)], [(0, 1), (1, 2)])
    with pytest.raises(StepTooLargeError):
        net.first_order_step({0: 0, 1: 0, 2: 0}, 0.3)  # K = 5
