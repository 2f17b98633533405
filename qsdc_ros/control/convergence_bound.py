"""The paper's Appendix B lower bound on the rate at which pinned phases converge.

Phase errors zeta_i = phi_i - phi* obey d zeta/dt = -sin zeta - B W sin(B^T zeta)
(eq. 40). With eps = max_i |zeta_i(0)| < pi/2 the box [-eps, eps]^n is invariant,
sinc(zeta_i) >= sinc(eps) and sinc(zeta_k - zeta_l) >= sinc(2 eps), so
V = ||zeta||^2 / 2 decays as dV/dt <= -2 mu V with

    mu = lambda_min(sinc(eps) I + sinc(2 eps) L),   L = B W B^T,

the graph Laplacian (unit weights: the paper's a_ij, and QDC's a'_ij). Note
that L always has the eigenvalue 0 (the all-ones vector), so mu = sinc(eps)
whatever the graph: the bound, as stated, does not depend on connectivity.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from scipy.linalg import eigvalsh


def sinc(x: float) -> float:
    """sin(x) / x, 1 at x = 0 (unnormalized, as in the paper)."""
    return 1.0 if x == 0 else math.sin(x) / x


def laplacian(ids: Iterable[int], edges: Iterable[tuple[int, int]]) -> np.ndarray:
    """Unit-weight graph Laplacian D - A over ``ids`` (dense, in ``ids`` order)."""
    index = {i: k for k, i in enumerate(ids)}
    lap = np.zeros((len(index), len(index)))
    for i, j in edges:
        a, b = index[i], index[j]
        lap[a, b] -= 1.0
        lap[b, a] -= 1.0
        lap[a, a] += 1.0
        lap[b, b] += 1.0
    return lap


def appendix_b_rate(ids: Iterable[int], edges: Iterable[tuple[int, int]], epsilon: float) -> dict[str, float | None]:
    """mu = lambda_min(sinc(eps) I + sinc(2 eps) L) for the graph (``ids``, ``edges``) and eps = ``epsilon`` (rad).

    Returns
    -------
    dict
        ``bound_rate`` mu (1/s), None when eps >= pi/2 (the bound does not apply), and
        ``laplacian_min_eigenvalue`` (0 up to rounding for every graph).
    """
    lap = laplacian(ids, edges)
    lam_min = float(eigvalsh(lap, subset_by_index=[0, 0])[0]) if len(lap) else 0.0
    if not 0.0 <= epsilon < 0.5 * math.pi:
        return {"bound_rate": None, "laplacian_min_eigenvalue": lam_min}
    mu = sinc(epsilon) + sinc(2.0 * epsilon) * lam_min  # eigenvalues of a I + b L are a + b lambda (b > 0)
    return {"bound_rate": mu, "laplacian_min_eigenvalue": lam_min}
