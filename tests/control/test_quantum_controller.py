"""One QSDC step against the paper's phase rule (eq. 35), and the controller's wiring."""

import numpy as np
import pytest

from qsdc_ros.control.quantum_controller import QuantumController
from qsdc_ros.control.signals import Measurement, TwinPair
from qsdc_ros.quantum.measurement import readout_qsdc
from qsdc_ros.quantum.register import LocalRegister
from qsdc_ros.quantum.states import bloch_vector, qubit_state


def eq35_rate(phi_i, theta_i, r_i, pinner, neighbours):
    """dphi_i/dt of paper eq. 35; neighbours are (phi_j, theta_j, r_j)."""
    rate = np.sin(pinner - phi_i)
    for phi_j, theta_j, r_j in neighbours:
        rate += (r_j * np.sin(theta_j)) / (r_i * np.sin(theta_i)) * np.sin(phi_j - phi_i)
    return rate


def one_step_rate(phi_i, theta_i, r_i, pinner, neighbours, dt):
    own = qubit_state(theta_i, phi_i, r_i)
    copies = [qubit_state(t, p, r) for p, t, r in neighbours]
    b = bloch_vector(LocalRegister(own, copies).evolve(pinner - phi_i, dt))
    return (readout_qsdc(b[0], b[1]) - phi_i) / dt


@pytest.mark.parametrize("seed", range(5))
def test_phase_update_follows_eq35_to_first_order(seed):
    rng = np.random.default_rng(seed)
    phi_i, theta_i, r_i = rng.uniform(0, 1.5), rng.uniform(0.4, 2.7), rng.uniform(0.5, 1)
    pinner = rng.uniform(0, 1.5)
    neighbours = [(rng.uniform(0, 1.5), rng.uniform(0.4, 2.7), rng.uniform(0.5, 1)) for _ in range(3)]
    expected = eq35_rate(phi_i, theta_i, r_i, pinner, neighbours)
    err = [abs(one_step_rate(phi_i, theta_i, r_i, pinner, neighbours, dt) - expected) for dt in (1e-2, 1e-3)]
    assert err[1] < 0.05 * max(1.0, abs(expected))   # close at small dt
    assert 7 < err[0] / err[1] < 13                   # and the gap shrinks like dt


def test_controller_step_uses_the_twin_registers_and_measurement():
    ctrl = QuantumController(der_id=2, mode="qsdc", phase0=0.4, seed=9, theta0=1.2)
    own = ctrl.outgoing(0)
    np.testing.assert_allclose(own.first, qubit_state(1.2, 0.4))
    assert ctrl.outgoing(0) is own  # one preparation per step
    nb = {1: TwinPair(qubit_state(0.9, 1.0), qubit_state(0.9, 1.0)), 3: TwinPair(qubit_state(2.0, 0.1),
                                                                                qubit_state(2.0, 0.1))}
    meas = Measurement(step=0, t=0.0, der_id=2, connected=True, neighbors=(1, 3), sharing_signal=0.8,
                       mixing_purity=0.7)
    cmd = ctrl.update(meas, nb, 0.01)
    b = bloch_vector(LocalRegister(own.first, [nb[1].first, nb[3].first]).evolve(0.8 - 0.4, 0.01))
    assert cmd.phase == pytest.approx(readout_qsdc(b[0], b[1]), abs=1e-14)  # mixing does not move atan2
    assert cmd.secondary == cmd.phase and cmd.step == 0 and cmd.der_id == 2
    with pytest.raises(KeyError, match="no pair from neighbours \\[3\\]"):
        ctrl.update(Measurement(1, 0.01, 2, True, (1, 3), 0.8), {1: nb[1]}, 0.01)


def test_qdc_prepares_on_the_equator_and_is_biased_by_mixing():
    ctrl = QuantumController(1, "qdc", phase0=np.pi / 6, seed=1)
    np.testing.assert_allclose(bloch_vector(ctrl.outgoing(0).first)[2], 0.0, atol=1e-15)
    cmd = ctrl.update(Measurement(0, 0.0, 1, True, (), np.pi / 6, mixing_purity=0.9), {}, 0.01)
    assert cmd.phase == pytest.approx(np.arccos(0.9 * np.cos(np.pi / 6)), abs=1e-12)


def test_same_seed_same_stream_different_der_different_stream():
    a = [QuantumController(4, "qsdc", 0.0, seed=5).outgoing(0).first for _ in range(2)]
    b = QuantumController(5, "qsdc", 0.0, seed=5).outgoing(0).first
    np.testing.assert_array_equal(a[0], a[1])
    assert not np.allclose(a[0], b)


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="mode"):
        QuantumController(1, "qkd", 0.0, 1)
    with pytest.raises(ValueError, match="pinner_gain"):
        QuantumController(1, "qsdc", 0.0, 1, pinner_gain=0.0)
