"""The secret network-wide phase key of the keyed QSDC mode (``qsdc-keyed``).

Every DER prepares its twins at phi_i + k_t and subtracts k_t after measuring.
Rz(k_t) on every qubit commutes with the swaps and with the relative pinning
rotation, so the control law is unchanged, while an eavesdropper who does not
know k_t sees phases spread uniformly over the circle.

Key material: k_t is derived from a pre-shared secret ``key_seed`` (the
scenario setting of that name; in a deployment it would come from a QKD
exchange such as BB84) and the step number, by SHA-256: every DER computes
the same k_t for step t without communicating, and a DER that missed steps
(disconnected) is still in step with the others.
"""

from __future__ import annotations

import hashlib
import math
import struct


def network_phase_key(key_seed: int, step: int) -> float:
    """k_t in [0, 2 pi) (rad) for ``step``, from the pre-shared ``key_seed``."""
    digest = hashlib.sha256(struct.pack("<qQ", key_seed, step)).digest()
    return 2.0 * math.pi * (int.from_bytes(digest[:8], "little") / 2.0 ** 64)
