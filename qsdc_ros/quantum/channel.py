"""The quantum channel between two DERs as a noise model: depolarizing with probability p per qubit.

Each transmitted qubit is replaced by the maximally mixed state with
probability p: rho -> (1 - p) rho + p I/2. A qubit measured in a basis it was
prepared in then gives the wrong outcome with probability p/2: the error rate
of an honest check copy and the QBER of an honest BB84 exchange. The receiver
applies the model to what arrives (in both engines), so an eavesdropper on
the link sees the states as sent and her forwarded states are depolarized too.
"""

from __future__ import annotations

import numpy as np


def depolarizing(rho: np.ndarray, p: float) -> np.ndarray:
    """One qubit through a depolarizing channel of probability ``p`` in [0, 1] (dimensionless).

    Scalar arithmetic on the four entries: this runs for every received copy.
    """
    if not 0.0 <= p <= 1.0:
        raise ValueError(f"depolarizing probability must lie in [0, 1], got {p}")
    if p == 0.0:
        return rho
    (r00, r01), (r10, r11) = rho.tolist()
    keep, mixed = 1.0 - p, 0.5 * p * (r00 + r11)
    return np.array([[keep * r00 + mixed, keep * r01], [keep * r10, keep * r11 + mixed]])


def depolarizing_batch(states: np.ndarray, p: float) -> np.ndarray:
    """``depolarizing`` on an (n, 2, 2) stack of density matrices."""
    if not 0.0 <= p <= 1.0:
        raise ValueError(f"depolarizing probability must lie in [0, 1], got {p}")
    if p == 0.0:
        return states
    trace = (states[:, 0, 0] + states[:, 1, 1])[:, None, None]
    return (1.0 - p) * states + p * 0.5 * trace * np.eye(2)
