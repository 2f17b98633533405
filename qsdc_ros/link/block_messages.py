"""The classical messages of one decoy-state BB84 block's post-processing, and how long each one is.

After the N pulses of a block (:mod:`.block`) the two ends run the post-processing of
Lim et al. 2014 (their Sec. II, steps 3-7) over the classical channel. Every message
must be authenticated before the key it leads to may be used; what that costs is
charged by :mod:`qsdc_ros.otp.supply` (a Wegman-Carter tag per message, paid from the
link's pool). The messages, in protocol order (A: the sender, B: the receiver; D the
detections of every basis pair, n_X and n_Z the matched-basis ones, l the final length):

=== ============ ==== ================================================= ========================================
#   message      from content                                           length (bits, before the header)
=== ============ ==== ================================================= ========================================
1   detections   B    which pulses B detected (gaps, Rice-coded) and    D (ceil(log2(N / D)) + 2) + D
                      his basis for each                                (Lim Sec. II step 3: "Bob announces")
2   sifting      A    her basis for each detected pulse                 D (step 3: basis reconciliation)
3   intensities  A    the decoy intensity of each sifted pulse          2 (n_X + n_Z) (step 3: three levels,
                                                                        2 bits each)
4   test bits    B    his bits of the test basis Z (all revealed)       n_Z (step 4: parameter estimation)
5   estimate     A    n_{X,k}, n_{Z,k}, m_{Z,k} per intensity and the   9 x 64 + 8 (step 4: the bounds of
                      decision to go on or abort                        Eqs. (2)-(5) need the counts)
6   syndrome     A    one-way error-correction syndrome                 ceil(lambda_EC) (step 5; f_EC n_X h(E_X))
7   verify       A    verification hash and its universal-hash seed     ceil(log2(2 / eps_cor)) + 64 (step 5)
8   verified     B    whether his corrected key hashes the same         8 (step 5: both must agree to go on)
9   amplify      A    the Toeplitz seed and the final length            n_X + l - 1 + 64 (step 6: privacy
                                                                        amplification)
=== ============ ==== ================================================= ========================================

Each message also carries :data:`HEADER_BYTES` of header (link, block, sequence
number, kind), which its tag covers. A block whose finite-key bound leaves no key
(or one its tags would eat) stops after message 5, the decision: messages 1-5
are what it exchanged. The mismatched-basis detections are not drawn by the
block simulation (only the matched cells are), so D is taken as their mean,
(n_X + n_Z) / (q_X^2 + (1 - q_X)^2). The error correction is one-way (a syndrome
of lambda_EC bits, as the block-level simulation's f_EC n_X h(E_X) models it); the
interactive Cascade of the per-pulse path has its own real messages, which
:mod:`qsdc_ros.otp.supply` counts from the exchange itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .finite_key import Counts, FiniteKeyParameters

#: bytes of header every message carries: link (2 x 2), block (4), sequence number (4), kind (4)
HEADER_BYTES = 16
#: bits of one count announced in the estimate message
COUNT_BITS = 64
#: bits of the seed of the verification hash (a universal family indexed by 64 bits)
VERIFY_SEED_BITS = 64
#: the messages of a block that completes, in protocol order: (name, sender, what it carries)
MESSAGES: tuple[tuple[str, str, str], ...] = (
    ("detections", "B", "which pulses B detected and his basis for each"),
    ("sifting", "A", "A's basis for each detected pulse"),
    ("intensities", "A", "the decoy intensity of each sifted pulse"),
    ("test bits", "B", "B's bits of the test basis Z, all revealed"),
    ("estimate", "A", "the counts per intensity and the decision to go on or abort"),
    ("syndrome", "A", "the error-correction syndrome, lambda_EC bits"),
    ("verify", "A", "the verification hash, log2(2/eps_cor) bits, and its seed"),
    ("verified", "B", "whether B's corrected key hashes the same"),
    ("amplify", "A", "the Toeplitz seed of privacy amplification and the final length"),
)
#: messages a block exchanges before it may abort (through the estimate and its decision)
UNTIL_DECISION = 5


@dataclass(frozen=True)
class Message:
    """One classical message of a block: its name, its sender ("A" or "B") and its length with the header
    (bytes)."""

    name: str
    sender: str
    bytes: int


def detections(counts: Counts, params: FiniteKeyParameters) -> int:
    """D, the block's detections in every basis pair (their mean for the mismatched pairs, which are not drawn)."""
    matched = params.basis_x ** 2 + (1.0 - params.basis_x) ** 2
    return math.ceil((counts.key_bits + float(sum(counts.n_z))) / matched)


def message_bits(counts: Counts, params: FiniteKeyParameters, leaked_ec: float, length: int) -> tuple[int, ...]:
    """The payload bits of the nine messages of :data:`MESSAGES` for a block with ``counts``, ``leaked_ec`` bits
    of syndrome and a final key of ``length`` bits (expected counts are rounded up)."""
    d = detections(counts, params)
    n_x, n_z = math.ceil(counts.key_bits), math.ceil(float(sum(counts.n_z)))
    gap_bits = math.ceil(math.log2(counts.pulses / d)) + 2 if d and math.isfinite(counts.pulses) else 2
    return (d * (gap_bits + 1), d, 2 * (n_x + n_z), n_z, 9 * COUNT_BITS + 8, math.ceil(max(0.0, leaked_ec)),
            math.ceil(math.log2(2.0 / params.eps_cor)) + VERIFY_SEED_BITS, 8, n_x + max(length, 1) - 1 + 64)


def block_messages(counts: Counts, params: FiniteKeyParameters, leaked_ec: float, length: int,
                   completes: bool = True) -> tuple[Message, ...]:
    """The messages of a block (bytes with the header): all nine when it ``completes``, else the first
    :data:`UNTIL_DECISION` (it aborted at the decision)."""
    bits = message_bits(counts, params, leaked_ec, length)
    out = tuple(Message(name, sender, HEADER_BYTES + -(-b // 8))
                for (name, sender, _), b in zip(MESSAGES, bits, strict=True))
    return out if completes else out[:UNTIL_DECISION]
