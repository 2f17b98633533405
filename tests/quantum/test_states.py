"""qsdc_ros.quantum.states: preparation, Bloch vectors, depolarizing, Rz."""

import numpy as np
import pytest

from qsdc_ros.quantum.states import PAULI_X, PAULI_Y, PAULI_Z, bloch_vector, depolarize, qubit_state, rz


@pytest.mark.parametrize("theta,phi,purity",
                         [(0.3, 1.1, 1.0), (1.96, 0.0, 0.7), (2.9, -2.5, 0.0), (np.pi / 2, np.pi / 6, 1)])
def test_prepared_state_is_a_density_matrix_with_the_right_bloch_vector(theta, phi, purity):
    rho = qubit_state(theta, phi, purity)
    assert np.trace(rho).real == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(rho, rho.conj().T, atol=1e-15)
    assert np.linalg.eigvalsh(rho).min() >= -1e-15
    expected = purity * np.array([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)])
    np.testing.assert_allclose(bloch_vector(rho), expected, atol=1e-15)
    for axis, pauli in enumerate((PAULI_X, PAULI_Y, PAULI_Z)):
        assert np.trace(rho @ pauli).real == pytest.approx(expected[axis], abs=1e-15)


def test_pure_state_matches_the_ket():
    theta, phi = 1.49, np.pi / 8
    ket = np.array([np.cos(theta / 2), np.exp(1j * phi) * np.sin(theta / 2)])
    np.testing.assert_allclose(qubit_state(theta, phi), np.outer(ket, ket.conj()), atol=1e-15)


def test_purity_out_of_range_is_refused():
    with pytest.raises(ValueError, match="purity"):
        qubit_state(1.0, 1.0, 1.5)


def test_depolarize_scales_the_bloch_vector():
    rho = qubit_state(1.2, 0.4)
    np.testing.assert_allclose(bloch_vector(depolarize(rho, 0.6)), 0.6 * bloch_vector(rho), atol=1e-15)
    np.testing.assert_allclose(depolarize(rho, 0.0), np.eye(2) / 2, atol=1e-15)


def test_rz_advances_the_phase():
    rho = qubit_state(0.8, 0.3)
    turned = rz(0.5) @ rho @ rz(0.5).conj().T
    np.testing.assert_allclose(turned, qubit_state(0.8, 0.8), atol=1e-15)
