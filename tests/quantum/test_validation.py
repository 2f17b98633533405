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


def test_scalar_qubit_path_agrees_with_the_numpy_validator():
    rng = np.random.default_rng(7)
    for _ in range(2000):
        rho = qubit_state(rng.uniform(0, np.pi), rng.uniform(-np.pi, np.pi), rng.uniform(0, 1))
        kind = rng.integers(5)
        if kind == 1:
            rho = rho + rng.normal(0, 1e-3) * np.eye(2)                      # trace off
        elif kind == 2:
            rho = rho + np.array([[0, rng.normal(0, 1e-3)], [0, 0]])          # not Hermitian
        elif kind == 3:
            rho = np.diag([1 + abs(rng.normal(0, 0.1)), -abs(rng.normal(0, 0.1))]).astype(complex)  # negative
        elif kind == 4:
            rho = rho.copy()
            rho[rng.integers(2), rng.integers(2)] = np.nan
        outcomes = []
        for check in (lambda rho=rho: validate_density_matrix(rho),
                      lambda rho=rho: density_matrix_from_parts(2, rho.real.ravel().tolist(),
                                                                rho.imag.ravel().tolist())):
            try:
                outcomes.append(("ok", check()))
            except DensityMatrixError as exc:
                outcomes.append((exc.defect, None))
        assert outcomes[0][0] == outcomes[1][0]
        if outcomes[0][0] == "ok":
            np.testing.assert_array_equal(outcomes[0][1], outcomes[1][1])
