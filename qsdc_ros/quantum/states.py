"""Single-qubit states and operators as plain complex numpy arrays.

Conventions: |0> is the north pole of the Bloch sphere, a qubit prepared from
(theta, phi) is cos(theta/2)|0> + e^{i phi} sin(theta/2)|1>, and
Rz(a) = diag(e^{-ia/2}, e^{ia/2}) advances phi by a.
"""

from __future__ import annotations

import cmath
import math

import numpy as np

IDENTITY = np.eye(2, dtype=complex)
PAULI_X = np.array([[0, 1], [1, 0]], dtype=complex)
PAULI_Y = np.array([[0, -1j], [1j, 0]], dtype=complex)
PAULI_Z = np.array([[1, 0], [0, -1]], dtype=complex)


def qubit_state(theta: float, phi: float, purity: float = 1.0) -> np.ndarray:
    """Density matrix of a qubit at polar angle ``theta`` and phase ``phi``.

    Parameters
    ----------
    theta : float
        Polar angle on the Bloch sphere (rad), 0 at |0>, pi at |1>.
    phi : float
        Azimuthal phase (rad).
    purity : float, optional
        Bloch-vector length r in [0, 1] (dimensionless); 1 gives the pure state,
        0 the maximally mixed state I/2.

    Returns
    -------
    numpy.ndarray
        2x2 complex density matrix (I + r n.sigma)/2.
    """
    if not 0.0 <= purity <= 1.0:
        raise ValueError(f"purity must lie in [0, 1], got {purity}")
    st = purity * math.sin(theta)
    z = purity * math.cos(theta)
    off = 0.5 * st * cmath.exp(1j * phi)  # rho_10 = (x + iy)/2
    return np.array([[0.5 * (1 + z), off.conjugate()], [off, 0.5 * (1 - z)]], dtype=complex)


def bloch_vector(rho: np.ndarray) -> np.ndarray:
    """Bloch vector (<sigma_x>, <sigma_y>, <sigma_z>) of a qubit density matrix (dimensionless)."""
    return np.array([2.0 * rho[1, 0].real, 2.0 * rho[1, 0].imag, (rho[0, 0] - rho[1, 1]).real])


def depolarize(rho: np.ndarray, purity: float) -> np.ndarray:
    """Shrink a qubit's Bloch vector by the factor ``purity`` (the mixing fault).

    Parameters
    ----------
    rho : numpy.ndarray
        2x2 density matrix.
    purity : float
        Factor r in [0, 1] (dimensionless): rho -> r rho + (1 - r) I/2.
    """
    if not 0.0 <= purity <= 1.0:
        raise ValueError(f"purity must lie in [0, 1], got {purity}")
    return purity * rho + (1.0 - purity) * 0.5 * np.trace(rho) * IDENTITY


def rz(angle: float) -> np.ndarray:
    """Rotation about z by ``angle`` (rad): diag(e^{-i a/2}, e^{i a/2})."""
    return np.diag([np.exp(-0.5j * angle), np.exp(0.5j * angle)])


def rotate_phase(rho: np.ndarray, angle: float) -> np.ndarray:
    """Rz(angle) rho Rz(angle)^H (advances the phase by ``angle``, rad) without matrix products."""
    (r00, r01), (r10, r11) = rho.tolist()
    turn = cmath.exp(1j * angle)
    return np.array([[r00, r01 * turn.conjugate()], [r10 * turn, r11]])
