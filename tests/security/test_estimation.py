"""The check-pair bound: optimal two-copy estimation fidelity 25/32 for theta uniform, phi uniform."""

from __future__ import annotations

import numpy as np
import pytest

from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.security.estimation import (
    CHECK_FAILURE_BOUND,
    PRIOR_MOMENTS,
    dual_certificate,
    optimal_fidelity,
    optimal_povm,
    spin1_operators,
)


def prior_grid(n_theta: int = 64, n_phi: int = 16):
    """Gauss-Legendre nodes in theta (uniform on (0, pi)) and a uniform grid in phi, with weights summing to 1."""
    x, w = np.polynomial.legendre.leggauss(n_theta)
    theta, wt = 0.5 * np.pi * (x + 1.0), 0.5 * w
    phi = 2 * np.pi * (np.arange(n_phi) + 0.5) / n_phi
    return [(t, p, a / n_phi) for t, a in zip(theta, wt, strict=True) for p in phi]


def bloch(theta, phi):
    return np.array([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)])


def test_closed_form_gives_the_haar_value_and_ours():
    assert optimal_fidelity(1 / 3, 1 / 3) == pytest.approx(3 / 4)      # (N+1)/(N+2) for N = 2
    assert optimal_fidelity(0.25, 0.5) == pytest.approx(25 / 32)
    assert pytest.approx(7 / 32) == CHECK_FAILURE_BOUND
    with pytest.raises(ValueError, match="b >= a/sqrt"):
        optimal_fidelity(0.5, 0.1)


def test_prior_moments_by_quadrature():
    grid = prior_grid()
    first = sum(w * bloch(t, p) for t, p, w in grid)
    second = sum(w * np.outer(bloch(t, p), bloch(t, p)) for t, p, w in grid)
    third = sum(w * np.einsum("i,j,k->ijk", *(3 * [bloch(t, p)])) for t, p, w in grid)
    np.testing.assert_allclose(first, 0, atol=1e-12)
    np.testing.assert_allclose(second, np.diag(PRIOR_MOMENTS), atol=1e-12)
    np.testing.assert_allclose(third, 0, atol=1e-12)


def test_dual_certificate_bounds_every_estimate():
    """Y - (M k).J >= 0 for every unit k: no two-copy measurement beats 1/2 + tr(Y)/4 = 25/32."""
    jops = spin1_operators()
    y, m = dual_certificate(), np.diag(PRIOR_MOMENTS)
    worst = np.inf
    for g in np.linspace(0, np.pi, 181):
        for h in np.linspace(0, 2 * np.pi, 37):
            a = sum(c * j for c, j in zip(m @ bloch(g, h), jops, strict=True))
            worst = min(worst, np.linalg.eigvalsh(y - a).min())
    assert worst > -1e-12
    assert 0.5 + np.trace(y).real / 4 == pytest.approx(25 / 32)


def test_optimal_measurement_attains_the_bound():
    elements, guesses = optimal_povm()
    np.testing.assert_allclose(elements.sum(axis=0), np.eye(4), atol=1e-12)
    assert all(np.linalg.eigvalsh(e).min() > -1e-12 for e in elements)
    fidelity = 0.0
    for t, p, w in prior_grid():
        rho = qubit_state(t, p)
        probs = np.einsum("mij,ji->m", elements, np.kron(rho, rho)).real
        fidelity += w * probs @ (0.5 * (1 + guesses @ bloch(t, p)))
    assert fidelity == pytest.approx(25 / 32, abs=1e-10)


def test_random_measurements_stay_below_the_bound():
    rng = np.random.default_rng(7)
    grid = prior_grid(32, 12)
    pairs = [(np.kron(qubit_state(t, p), qubit_state(t, p)), bloch(t, p), w) for t, p, w in grid]
    for _ in range(40):
        m = int(rng.integers(2, 9))
        z = rng.normal(size=(m, 4)) + 1j * rng.normal(size=(m, 4))
        u, _, vh = np.linalg.svd(z, full_matrices=False)
        v = u @ vh                                    # m x 4 isometry: rank-one POVM v_k^H v_k
        elements = np.einsum("ki,kj->kij", v.conj(), v)
        means = sum(w * np.einsum("mij,ji->m", elements, r).real[:, None] * n for r, n, w in pairs)
        assert 0.5 + 0.5 * np.linalg.norm(means, axis=1).sum() <= 25 / 32 + 1e-12
