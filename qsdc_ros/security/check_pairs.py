"""Check pairs: the receiver's measurement of a check pair in the basis {|psi_c>, |psi_c_perp>}.

On a check step of link i>j (:class:`~qsdc_ros.security.link_keys.LinkDraw`)
DER i sends two copies of |psi_c> = cos(theta_c/2)|0> + e^{i phi_c} sin(theta_c/2)|1>
instead of its state. DER j, who knows (theta_c, phi_c) from the link's key
stream, measures each received copy rho in {|psi_c>, |psi_c_perp>}; the copy
fails with probability 1 - <psi_c|rho|psi_c> = (1 - n_c . r)/2 (n_c and r the
Bloch vectors). An honest noiseless channel never fails.

The outcomes are drawn from SHA-256 of (seed, step, source, destination), not
from a running generator, so they do not depend on the order in which packets
arrive: a ROS run gives the in-process run's outcomes.
"""

from __future__ import annotations

import hashlib
import math
import struct

import numpy as np

_TWO_64 = 2.0 ** 64


def check_failure_probability(rho: np.ndarray, theta_c: float, phi_c: float) -> float:
    """Probability (dimensionless) that copy ``rho`` fails the check against (theta_c, phi_c) (rad)."""
    (r00, _), (r10, r11) = rho.tolist()
    st = math.sin(theta_c)
    overlap = 2.0 * (r10.real * st * math.cos(phi_c) + r10.imag * st * math.sin(phi_c)) \
        + (r00 - r11).real * math.cos(theta_c)
    return min(1.0, max(0.0, 0.5 * (1.0 - overlap)))


def check_uniforms(seed: int, step: int, source: int, destination: int) -> tuple[float, float]:
    """The two uniforms in [0, 1) that decide the outcomes of the two copies of a check pair."""
    digest = hashlib.sha256(b"qsdc check outcome" + struct.pack("<qqqq", seed, step, source, destination)).digest()
    a, b = struct.unpack("<2Q", digest[:16])
    return a / _TWO_64, b / _TWO_64


def measure_check_pair(first: np.ndarray, second: np.ndarray, theta_c: float, phi_c: float, seed: int, step: int,
                       source: int, destination: int) -> tuple[bool, bool]:
    """(first copy failed, second copy failed) for the two received copies (2x2 density matrices) of a check pair."""
    u1, u2 = check_uniforms(seed, step, source, destination)
    return (u1 < check_failure_probability(first, theta_c, phi_c),
            u2 < check_failure_probability(second, theta_c, phi_c))
