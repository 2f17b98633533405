"""Twin measurements (exact and sampled) and the QSDC / QDC readouts."""

import numpy as np
import pytest

from qsdc_ros.quantum.measurement import measure_expectation, readout_qdc, readout_qsdc
from qsdc_ros.quantum.states import qubit_state


def test_exact_expectations_and_readouts():
    theta, phi, r = 1.1, 0.7, 0.6
    rho = qubit_state(theta, phi, r)
    ex, ey = measure_expectation(rho, 0, 0, None), measure_expectation(rho, 1, 0, None)
    assert ex == pytest.approx(r * np.sin(theta) * np.cos(phi), abs=1e-15)
    assert readout_qsdc(ex, ey) == pytest.approx(phi, abs=1e-14)  # blind to theta and r
    assert readout_qdc(ex, ey) == pytest.approx(np.arccos(r * np.sin(theta) * np.cos(phi)), abs=1e-14)
    assert abs(readout_qdc(ex, ey) - phi) > 0.3  # arccos is wrong off the pure equator


def test_sampled_expectation_is_unbiased_with_binomial_spread():
    rho = qubit_state(1.0, 0.4)
    exact = measure_expectation(rho, 0, 0, None)
    rng = np.random.default_rng(3)
    samples = np.array([measure_expectation(rho, 0, 500, rng) for _ in range(2000)])
    assert samples.mean() == pytest.approx(exact, abs=4 * np.sqrt((1 - exact ** 2) / 500 / 2000))
    assert samples.std() == pytest.approx(np.sqrt((1 - exact ** 2) / 500), rel=0.1)
    assert set(np.unique(np.round(samples * 500))) <= set(range(-500, 501, 2))


def test_negative_shots_refused():
    with pytest.raises(ValueError, match="shots"):
        measure_expectation(np.eye(2) / 2, 0, -1, np.random.default_rng(0))
