"""Two-copy estimation of a data state: the best an intercept-resend attacker can do, and the bound it gives.

A check pair is two copies of |psi> = cos(theta/2)|0> + e^{i phi} sin(theta/2)|1>
with theta uniform in (0, pi) and phi uniform in [0, 2 pi) -- the distribution
of the keyed data states, so a check looks like data. The receiver measures
each copy in {|psi>, |psi_perp>}. An attacker who measures both copies and
forwards states prepared from her outcome (measure-and-prepare) makes a
checked copy pass with probability at most the optimal two-copy estimation
fidelity F_2 of this distribution; each checked copy fails with probability
at least 1 - F_2.

Derivation (the Haar figure (N+1)/(N+2) = 3/4 does not apply: theta uniform is
not Haar). Two copies live on the symmetric subspace, a spin 1 with
operators J; there psi (x) psi = I/3 + n.J/2 + (a rank-2 tensor part), n the
Bloch vector. For a POVM {E_m} with guesses chi_m (Bloch vectors c_m),

    F = sum_m E[tr(E_m psi psi) (1 + c_m.n)/2] = 1/2 + 1/2 sum_m |E[tr(E_m psi psi) n]|.

The prior has E[n] = 0, zero third moments and second moments
M = E[n n^T] = diag(a, a, b) with a = E[sin^2 theta cos^2 phi] = 1/4 and
b = E[cos^2 theta] = 1/2, so E[tr(E_m psi psi) n] = M t_m / 2 with
t_m = tr(E_m J), and F = 1/2 + 1/4 max sum_m |M t_m|. For every unit k,
Y = diag(b, a^2/b, b) (basis m = +1, 0, -1) satisfies Y >= (M k).J (its
determinant against (M k).J vanishes identically and its minors are
positive when b >= a / sqrt 2), hence
sum_m |M t_m| = sum_m max_k tr(E_m (M k).J) <= tr Y = 2b + a^2/b, and the
six-outcome covariant POVM of :func:`optimal_povm` attains it:

    F_2 = 1/2 + (2b + a^2/b)/4 = 25/32,   failure per checked copy >= 7/32 ~ 0.219.

For the Haar prior (a = b = 1/3) the same steps give the familiar 3/4.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

#: E[n n^T] of the data-state prior (theta uniform in (0, pi), phi uniform): diag(a, a, b)
PRIOR_MOMENTS = (0.25, 0.25, 0.5)


def optimal_fidelity(a: float, b: float) -> float:
    """Best average fidelity F_2 of a two-copy estimate for a prior with second moments diag(a, a, b).

    Valid for priors invariant under phase rotations with zero first and third
    moments (see the module docstring) and b >= a / sqrt(2).

    Parameters
    ----------
    a, b : float
        E[x^2] = E[y^2] and E[z^2] of the Bloch vector (dimensionless); a = b = 1/3 is Haar.

    Returns
    -------
    float
        F_2 (dimensionless): 1/2 + (2 b + a^2 / b) / 4.
    """
    if b < a / math.sqrt(2.0):
        raise ValueError(f"the closed form needs b >= a/sqrt(2), got a = {a}, b = {b}")
    return 0.5 + (2.0 * b + a * a / b) / 4.0


#: the least probability (dimensionless) that a checked copy fails against any measure-and-prepare attacker
CHECK_FAILURE_BOUND = 1.0 - optimal_fidelity(PRIOR_MOMENTS[0], PRIOR_MOMENTS[2])  # 7/32


def spin1_operators() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """J_x, J_y, J_z of spin 1 in the basis m = +1, 0, -1 (= |00>, (|01>+|10>)/sqrt 2, |11>)."""
    s = 1.0 / math.sqrt(2.0)
    jx = s * np.array([[0, 1, 0], [1, 0, 1], [0, 1, 0]], dtype=complex)
    jy = s * np.array([[0, -1j, 0], [1j, 0, -1j], [0, 1j, 0]], dtype=complex)
    jz = np.diag([1.0, 0.0, -1.0]).astype(complex)
    return jx, jy, jz


def dual_certificate(a: float = PRIOR_MOMENTS[0], b: float = PRIOR_MOMENTS[2]) -> np.ndarray:
    """Y = diag(b, a^2/b, b): Y >= (M k).J for every unit k, so 1/2 + tr(Y)/4 bounds every two-copy estimate."""
    return np.diag([b, a * a / b, b]).astype(complex)


#: the symmetric subspace of two qubits as columns: |00>, (|01> + |10>)/sqrt 2, |11>
_SYMMETRIC = np.array([[1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 1]], dtype=complex) / np.array([1, math.sqrt(2), 1])


@lru_cache(maxsize=1)
def optimal_povm() -> tuple[np.ndarray, np.ndarray]:
    """The two-copy measurement that attains F_2 = 25/32 for the data-state prior, and its guesses.

    Six rank-one elements (1/2)|e><e| on the symmetric subspace: two seeds
    e ~ (cot(g/2)/(2 sqrt 2), 1, tan(g/2)/(2 sqrt 2)) with tan^2(g/2) = 8 -+ sqrt 63
    (each the null vector of Y - (M k).J for k at polar angle g), each turned about z by
    0, 2 pi/3, 4 pi/3; a seventh element projects on the singlet (never hit by two
    identical copies). The guess of an element is the Bloch vector along M <e|J|e>.

    Returns
    -------
    elements : numpy.ndarray
        (7, 4, 4) POVM elements on two qubits; they sum to the identity.
    guesses : numpy.ndarray
        (7, 3) unit Bloch vectors of the states the attacker prepares for each outcome.
    """
    jops = spin1_operators()
    moments = np.diag(PRIOR_MOMENTS)
    elements, guesses = [], []
    for t in (8.0 - math.sqrt(63.0), 8.0 + math.sqrt(63.0)):  # tan^2(g/2) of the seed and of its mirror
        half = math.sqrt(t)
        seed = np.array([1.0 / (2.0 * math.sqrt(2.0) * half), 1.0, half / (2.0 * math.sqrt(2.0))], dtype=complex)
        seed /= np.linalg.norm(seed)
        for alpha in (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0):
            e = seed * np.exp(-1j * alpha * np.array([1.0, 0.0, -1.0]))
            bloch = moments @ np.array([np.vdot(e, j @ e).real for j in jops])
            v = _SYMMETRIC @ e
            elements.append(0.5 * np.outer(v, v.conj()))
            guesses.append(bloch / np.linalg.norm(bloch))
    singlet = np.array([0, 1, -1, 0], dtype=complex) / math.sqrt(2.0)
    elements.append(np.outer(singlet, singlet.conj()))
    guesses.append(np.array([0.0, 0.0, 1.0]))
    return np.array(elements), np.array(guesses)
