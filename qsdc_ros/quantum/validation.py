"""Validation of density matrices that arrive from outside (a channel, a file).

Every defect class has its own :class:`DensityMatrixError` ``defect`` code and
message, so a receiver can log and count rejections by reason.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

#: Default absolute tolerance for Hermiticity, trace and positivity checks.
DEFAULT_ATOL = 1e-9

DEFECTS = ("size", "shape", "not_finite", "not_hermitian", "trace", "not_positive")


class DensityMatrixError(ValueError):
    """A matrix is not a valid density matrix; ``defect`` names the reason (see ``DEFECTS``)."""

    def __init__(self, defect: str, message: str):
        super().__init__(message)
        self.defect = defect


def validate_density_matrix(rho: ArrayLike, dim: int = 2, atol: float = DEFAULT_ATOL) -> np.ndarray:
    """Check that ``rho`` is a ``dim`` x ``dim`` density matrix and return it as complex128.

    Parameters
    ----------
    rho : array_like
        Candidate matrix.
    dim : int
        Expected Hilbert-space dimension.
    atol : float
        Absolute tolerance (dimensionless) for ``||rho - rho^H||_max``, ``|tr rho - 1|``
        and the smallest eigenvalue (must be >= -atol).

    Raises
    ------
    DensityMatrixError
        With ``defect`` one of ``shape``, ``not_finite``, ``not_hermitian``, ``trace``,
        ``not_positive``.
    """
    arr = np.asarray(rho)
    if arr.shape != (dim, dim):
        raise DensityMatrixError("shape", f"density matrix has shape {arr.shape}, expected ({dim}, {dim})")
    try:
        arr = arr.astype(complex)
    except (TypeError, ValueError) as exc:
        raise DensityMatrixError("not_finite", f"density matrix entries are not numbers: {exc}") from None
    if not np.all(np.isfinite(arr)):
        raise DensityMatrixError("not_finite", "density matrix has NaN or infinite entries")
    asym = float(np.max(np.abs(arr - arr.conj().T)))
    if asym > atol:
        raise DensityMatrixError("not_hermitian", f"density matrix is not Hermitian (max |rho - rho^H| = {asym:.3g})")
    tr = complex(np.trace(arr))
    if abs(tr - 1.0) > atol:
        raise DensityMatrixError("trace", f"density matrix trace is {tr.real:.12g}, expected 1")
    lowest = float(np.linalg.eigvalsh(0.5 * (arr + arr.conj().T))[0])
    if lowest < -atol:
        raise DensityMatrixError("not_positive", f"density matrix has a negative eigenvalue {lowest:.3g}")
    return arr


def density_matrix_from_parts(dim: int, real: Sequence[float], imag: Sequence[float],
                              expected_dim: int = 2, atol: float = DEFAULT_ATOL) -> np.ndarray:
    """Rebuild and validate a density matrix from its row-major real and imaginary parts.

    This is the decoder of the wire format of ``qsdc_msgs/DensityMatrix``.

    Raises
    ------
    DensityMatrixError
        ``size`` when ``dim`` or the part lengths are wrong, else as :func:`validate_density_matrix`.
    """
    if dim != expected_dim:
        raise DensityMatrixError("size", f"density matrix dim is {dim}, expected {expected_dim}")
    n = expected_dim * expected_dim
    if len(real) != n or len(imag) != n:
        raise DensityMatrixError(
            "size", f"density matrix has {len(real)} real and {len(imag)} imaginary entries, expected {n} each")
    if expected_dim == 2:
        return _qubit_from_parts(list(real), list(imag), atol)
    arr = (np.asarray(real, dtype=float) + 1j * np.asarray(imag, dtype=float)).reshape(expected_dim, expected_dim)
    return validate_density_matrix(arr, expected_dim, atol)


def _qubit_from_parts(re: list, im: list, atol: float) -> np.ndarray:
    """The checks of :func:`validate_density_matrix` for one qubit, in scalar arithmetic.

    This is the receive path of every channel packet; numpy's per-call overhead on
    2x2 matrices costs more than the checks. For a Hermitian 2x2 matrix the smaller
    eigenvalue is tr/2 - sqrt(((a - d)/2)^2 + |b|^2).
    """
    # a finite sum means finite entries; an infinite one may be an overflow of finite entries: check each
    if not math.isfinite(sum(re) + sum(im)) and not all(math.isfinite(v) for v in (*re, *im)):
        raise DensityMatrixError("not_finite", "density matrix has NaN or infinite entries")
    asym = max(abs(re[1] - re[2]), abs(im[1] + im[2]), 2 * abs(im[0]), 2 * abs(im[3]))
    if asym > atol:
        raise DensityMatrixError("not_hermitian", f"density matrix is not Hermitian (max |rho - rho^H| = {asym:.3g})")
    trace = re[0] + re[3]
    if abs(trace - 1.0) > atol or abs(im[0] + im[3]) > atol:
        raise DensityMatrixError("trace", f"density matrix trace is {trace:.12g}, expected 1")
    b_re, b_im = 0.5 * (re[1] + re[2]), 0.5 * (im[1] - im[2])
    lowest = 0.5 * trace - math.sqrt((0.5 * (re[0] - re[3])) ** 2 + b_re * b_re + b_im * b_im)
    if lowest < -atol:
        raise DensityMatrixError("not_positive", f"density matrix has a negative eigenvalue {lowest:.3g}")
    return np.array([[complex(re[0], im[0]), complex(re[1], im[1])], [complex(re[2], im[2]), complex(re[3], im[3])]])


def validate_qubit_batch(states: ArrayLike, atol: float = DEFAULT_ATOL) -> np.ndarray:
    """Check a stack of qubit density matrices at once and return it as complex128 of shape (n, 2, 2).

    The checks of :func:`validate_density_matrix`, vectorized (a BB84 batch holds thousands of qubits).

    Parameters
    ----------
    states : array_like
        Candidate matrices, shape (n, 2, 2).
    atol : float
        Absolute tolerance (dimensionless), as for :func:`validate_density_matrix`.

    Raises
    ------
    DensityMatrixError
        With ``defect`` as for :func:`validate_density_matrix`; the message names the first bad qubit.
    """
    arr = np.asarray(states)
    if arr.ndim != 3 or arr.shape[1:] != (2, 2):
        raise DensityMatrixError("shape", f"qubit batch has shape {arr.shape}, expected (n, 2, 2)")
    try:
        arr = arr.astype(complex)
    except (TypeError, ValueError) as exc:
        raise DensityMatrixError("not_finite", f"qubit batch entries are not numbers: {exc}") from None

    def first(bad: np.ndarray) -> int:
        return int(np.flatnonzero(bad)[0])

    bad = ~np.isfinite(arr).all(axis=(1, 2))
    if bad.any():
        raise DensityMatrixError("not_finite", f"qubit {first(bad)} of the batch has NaN or infinite entries")
    asym = np.abs(arr - arr.conj().transpose(0, 2, 1)).max(axis=(1, 2))
    if (asym > atol).any():
        k = first(asym > atol)
        raise DensityMatrixError("not_hermitian", f"qubit {k} of the batch is not Hermitian (max |rho - rho^H| = "
                                                  f"{asym[k]:.3g})")
    trace = arr[:, 0, 0] + arr[:, 1, 1]
    bad = np.abs(trace - 1.0) > atol
    if bad.any():
        k = first(bad)
        raise DensityMatrixError("trace", f"qubit {k} of the batch has trace {trace[k].real:.12g}, expected 1")
    a, d, b = arr[:, 0, 0].real, arr[:, 1, 1].real, 0.5 * (arr[:, 0, 1] + arr[:, 1, 0].conj())
    lowest = 0.5 * (a + d) - np.sqrt((0.5 * (a - d)) ** 2 + np.abs(b) ** 2)
    bad = lowest < -atol
    if bad.any():
        k = first(bad)
        raise DensityMatrixError("not_positive", f"qubit {k} of the batch has a negative eigenvalue {lowest[k]:.3g}")
    return arr
