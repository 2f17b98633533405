"""Toeplitz hashing over GF(2): the universal hash family of privacy amplification and key verification.

An m x n Toeplitz matrix T with T[i, j] = s[i - j + n - 1] is fixed by m + n - 1
seed bits s; x -> T x (mod 2) is a universal hash family (Carter-Wegman), so by
the leftover hash lemma it extracts m nearly uniform bits from an n-bit string
about which an eavesdropper knows at most n - m - 2 log2(1/eps) bits.
T x is a slice of the convolution s * x, computed here with an FFT (exact: the
integer sums stay far below 2^52).
"""

from __future__ import annotations

import numpy as np


def toeplitz_hash(seed: np.ndarray, bits: np.ndarray, length: int) -> np.ndarray:
    """T x mod 2 for the ``length`` x n Toeplitz matrix of ``seed`` (length + n - 1 bits) and n ``bits``.

    Parameters
    ----------
    seed : numpy.ndarray
        0/1 array of ``length + len(bits) - 1`` seed bits.
    bits : numpy.ndarray
        0/1 array x of n bits.
    length : int
        Output bits m.

    Returns
    -------
    numpy.ndarray
        ``length`` output bits (uint8).
    """
    n = len(bits)
    if len(seed) != length + n - 1:
        raise ValueError(f"a {length} x {n} Toeplitz matrix needs {length + n - 1} seed bits, got {len(seed)}")
    if length == 0 or n == 0:
        return np.zeros(length, dtype=np.uint8)
    # scipy.signal takes about a second to import: only a BB84 exchange hashes, so only it pays for that
    from scipy.signal import fftconvolve

    counts = fftconvolve(np.asarray(seed, dtype=float), np.asarray(bits, dtype=float))[n - 1:n - 1 + length]
    return (np.rint(counts).astype(np.int64) & 1).astype(np.uint8)
