"""Every defect class of an incoming density matrix is rejected with its own message."""

import numpy as np
import pytest

from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.quantum.validation import DensityMatrixError, density_matrix_from_parts, validate_density_matrix


def test_valid_states_pass_unchanged():
    for rho in (qubit_state(1.0, 2.0), qubit_state(0.1, -1.0, 0.3), np.eye(2) / 2):
        np.testing.assert_array_equal(validate_density_matrix(rho), rho)


def _defect(rho):
    with pytest.raises(DensityMatrixError) as info:
        validate_density_matrix(rho)
    return info.value


def test_wrong_shape():
    err = _defect(np.eye(3) / 3)
    assert err.defect == "shape" and "shape (3, 3)" in str(err)


def test_not_finite():
    rho = qubit_state(1.0, 1.0)
    rho[0, 1] = np.nan
    err = _defect(rho)
    assert err.defect == "not_finite" and "NaN" in str(err)
    rho[0, 1] = np.inf
    assert _defect(rho).defect == "not_finite"


def test_not_hermitian():
    rho = qubit_state(1.0, 1.0)
    rho[0, 1] += 0.1
    err = _defect(rho)
    assert err.defect == "not_hermitian" and "Hermitian" in str(err)


def test_trace_not_one():
    err = _defect(np.diag([0.7, 0.5]).astype(complex))
    assert err.defect == "trace" and "trace is 1.2" in str(err)


def test_negative_eigenvalue():
    err = _defect(np.array([[1.2, 0], [0, -0.2]], dtype=complex))
    assert err.defect == "not_positive" and "negative eigenvalue" in str(err)


def test_tolerance_is_respected():
    rho = qubit_state(1.0, 1.0)
    rho[0, 0] += 1e-11
    validate_density_matrix(rho)           # within the default 1e-9
    with pytest.raises(DensityMatrixError):
        validate_density_matrix(rho, atol=1e-13)


def test_wire_parts_with_the_wrong_size():
    with pytest.raises(DensityMatrixError) as info:
        density_matrix_from_parts(2, [0.5, 0, 0], [0, 0, 0, 0])
    assert info.value.defect == "size" and "3 real" in str(info.value)
    with pytest.raises(DensityMatrixError) as info:
        density_matrix_from_parts(3, [0.0] * 9, [0.0] * 9)
    assert info.value.defect == "size" and "dim is 3" in str(info.value)


def test_wire_parts_round_trip():
    rho = qubit_state(2.0, -0.7, 0.9)
    back = density_matrix_from_parts(2, rho.real.ravel().tolist(), rho.imag.ravel().tolist())
    np.testing.assert_array_equal(back, rho)
