"""BB84 on one directed link i>j, as two message-passing state machines: the sender and the receiver.

The sender (Alice, DER i) prepares each qubit in a random basis (Z or X) with
a random bit, from her own seeded generator, and sends them as density
matrices on the link's quantum channel (:class:`~qsdc_ros.security.bb84_messages.QubitBatch`).
The receiver (Bob, DER j) passes each through the channel model (depolarizing,
:mod:`qsdc_ros.quantum.channel`) and measures it in a random basis of his own.
Then, over the authenticated classical link
(:class:`~qsdc_ros.security.bb84_messages.ClassicalMessage`, HMAC under the link's
pre-shared key): sifting (keep the positions where the bases agree), error
estimation on a random sample of the sifted bits (abort above 11 % QBER),
error correction (:mod:`qsdc_ros.security.reconciliation`), a verification
hash, and privacy amplification by Toeplitz hashing (:mod:`qsdc_ros.security.toeplitz`)
down to

    n_final = n_key (1 - h(Q_u)) - leaked - 2 log2(1/eps),   Q_u = QBER + sqrt(ln(1/eps) / (2 n_sample)),

bits (h the binary entropy, ``leaked`` every parity and hash bit disclosed,
eps = 1e-10); fewer than 256 bits also abort. Both ends reach the same
status and the same key; neither needs anything but the messages, so a
transport (the in-process driver :mod:`qsdc_ros.security.key_exchange`, or ROS
topics) only has to carry them. Each party's ``receive`` returns the messages
to send in reply.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..quantum.channel import depolarizing_batch
from .bb84_messages import ClassicalMessage, QubitBatch, pack_bits, unpack_bits
from .reconciliation import PASSES, Cascade, block_parities, first_block_size, permutation
from .toeplitz import toeplitz_hash

#: seeds of the parties' generators: (run seed, role, source, destination)
ALICE, BOB, BOB_OUTCOMES = 0xBB8401, 0xBB8402, 0xBB8403
#: bits of the verification hash
VERIFY_BITS = 64
#: question rounds the receiver allows per error-correction pass (bisection needs about log2 of the block size)
MAX_ROUNDS = 200

#: the four BB84 states as density matrices, [basis][bit]: Z: |0>, |1>; X: |+>, |->
BASIS_STATES = np.array([[[[1, 0], [0, 0]], [[0, 0], [0, 1]]],
                         [[[0.5, 0.5], [0.5, 0.5]], [[0.5, -0.5], [-0.5, 0.5]]]], dtype=complex)


@dataclass(frozen=True)
class Bb84Config:
    """What both ends of an exchange agree on beforehand.

    Attributes
    ----------
    qubits : int
        Qubits the sender sends.
    batch : int
        Qubits per :class:`QubitBatch`.
    sample_fraction : float
        Fraction of the sifted bits disclosed for error estimation.
    qber_abort : float
        Abort when the estimated QBER exceeds this (0.11: where 1 - 2 h(Q) reaches 0).
    min_final_bits : int
        Abort when privacy amplification would leave fewer bits.
    epsilon : float
        Failure probability of the estimate and of privacy amplification (dimensionless).
    channel_noise : float
        Depolarizing probability per qubit of the receiver's channel model.
    """

    qubits: int = 32768
    batch: int = 4096
    sample_fraction: float = 0.25
    qber_abort: float = 0.11
    min_final_bits: int = 256
    epsilon: float = 1e-10
    channel_noise: float = 0.0


@dataclass
class Bb84Result:
    """The outcome of an exchange at one end; bit counts are of the sifted key, the sample, the key after the
    sample, the disclosed parities and hash bits, and the final key."""

    link: tuple[int, int]
    status: str = "running"
    reason: str = ""
    qber: float = math.nan
    sifted_bits: int = 0
    sample_bits: int = 0
    key_bits: int = 0
    leaked_bits: int = 0
    final_bits: int = 0
    key: bytes | None = None

    def as_dict(self) -> dict:
        """The ``keys.json`` entry of the link (never the key itself)."""
        return {"qber": self.qber, "sifted_bits": self.sifted_bits, "sample_bits": self.sample_bits,
                "key_bits": self.key_bits, "leaked_bits": self.leaked_bits, "final_bits": self.final_bits,
                "status": self.status, **({"reason": self.reason} if self.reason else {})}


def probability_of_zero(states: np.ndarray, bases: np.ndarray) -> np.ndarray:
    """P(bit 0) of each (n, 2, 2) state measured in its basis (0 = Z: <0|rho|0>, 1 = X: <+|rho|+>)."""
    return np.where(bases == 0, states[:, 0, 0].real, 0.5 + states[:, 1, 0].real)


def binary_entropy(q: float) -> float:
    """h(q) = -q log2 q - (1 - q) log2 (1 - q) (bits)."""
    if q <= 0.0 or q >= 1.0:
        return 0.0
    return -q * math.log2(q) - (1.0 - q) * math.log2(1.0 - q)


def final_length(config: Bb84Config, key_bits: int, sample_bits: int, qber: float, leaked: int) -> int:
    """Bits privacy amplification keeps (a multiple of 8, possibly <= 0): see the module docstring."""
    upper = min(0.5, qber + math.sqrt(math.log(1.0 / config.epsilon) / (2.0 * max(1, sample_bits))))
    n = key_bits * (1.0 - binary_entropy(upper)) - leaked - 2.0 * math.log2(1.0 / config.epsilon)
    return 8 * math.floor(n / 8)


class _Party:
    """What both ends share: authentication, sequence numbers, sifting and the outcome."""

    role = ""
    peer = ""

    def __init__(self, link: tuple[int, int], config: Bb84Config, auth_key: bytes):
        self.link: tuple[int, int] = (link[0], link[1])
        self.config, self.auth_key = config, auth_key
        self.result = Bb84Result(self.link)
        self._seq_out = self._seq_in = 0
        self.key: np.ndarray | None = None
        self._pass = 0

    @property
    def done(self) -> bool:
        """True once the exchange ended here, with a key or aborted."""
        return self.result.status != "running"

    @property
    def expected_seq(self) -> int:
        """Sequence number of the next classical message this end accepts from the other."""
        return self._seq_in

    def abort(self, reason: str) -> None:
        """End the exchange here without a key (a transport gave up on it: the other end went silent, say)."""
        if not self.done:
            self._abort(reason)

    def _send(self, kind: str, **payload: Any) -> ClassicalMessage:
        msg = ClassicalMessage(self.link, self.role, self._seq_out, kind, payload).sign(self.auth_key)
        self._seq_out += 1
        return msg

    def _abort(self, reason: str, tell: bool = False) -> list[ClassicalMessage]:
        self.result.status, self.result.reason, self.key = "aborted", reason, None
        return [self._send("abort", reason=reason)] if tell else []

    def _accept(self, msg: ClassicalMessage) -> bool:
        """Check sender, order and tag; abort (False) on any mismatch."""
        if msg.link != self.link or msg.sender != self.peer or msg.seq != self._seq_in or not msg.verify(self.auth_key):
            self._abort(f"classical message {msg.kind!r} #{msg.seq} from {msg.sender} failed authentication")
            return False
        self._seq_in += 1
        return True

    def _sift(self, mine: np.ndarray, theirs: np.ndarray, sample: str) -> None:
        """Sifted positions, the sample among them, and the key bits that remain."""
        self.sifted = np.flatnonzero(mine == theirs)
        self.sample = unpack_bits(sample, len(self.sifted)).astype(bool)
        self.result.sifted_bits = len(self.sifted)
        self.result.sample_bits = int(self.sample.sum())
        self.result.key_bits = len(self.sifted) - self.result.sample_bits

    def _estimate(self, a: np.ndarray, b: np.ndarray) -> bool:
        """QBER of the sample; False (aborted) above the threshold."""
        self.result.qber = float(np.mean(a != b)) if len(a) else math.nan
        if not self.result.qber <= self.config.qber_abort:
            self._abort(f"QBER {self.result.qber:.3f} above the {self.config.qber_abort:.0%} abort threshold "
                        f"({len(a)} sample bits): an eavesdropper on the exchange, or a bad channel")
            return False
        return True

    @property
    def _kept(self) -> np.ndarray:
        """:attr:`key` once the sample passed (the messages after that, in sequence, are the only readers)."""
        if self.key is None:
            raise RuntimeError(f"link {self.link}: no sifted key yet")
        return self.key

    def _finish(self, seed_hex: str, length: int) -> None:
        seed = unpack_bits(seed_hex, length + len(self._kept) - 1)
        final = toeplitz_hash(seed, self._kept, length)
        self.result.final_bits, self.result.key = length, np.packbits(final).tobytes()
        self.result.status = "ok"


class Bb84Alice(_Party):
    """The sender of link i>j (DER i).

    Parameters
    ----------
    link : (int, int)
        (sender, receiver).
    config : Bb84Config
    seed : int
        Run seed; her generator is default_rng([seed, ALICE, i, j]).
    auth_key : bytes
        The link's pre-shared authentication key.
    """

    role, peer = "alice", "bob"

    #: the prefix sums of each pass's shuffled key, one row per pass (set by the first pass's parities)
    _prefixes: np.ndarray

    def __init__(self, link: tuple[int, int], config: Bb84Config, seed: int, auth_key: bytes):
        super().__init__(link, config, auth_key)
        self.rng = np.random.default_rng([seed, ALICE, *self.link])
        self.bits = self.rng.integers(0, 2, config.qubits, dtype=np.uint8)
        self.bases = self.rng.integers(0, 2, config.qubits, dtype=np.uint8)

    def start(self) -> list[QubitBatch]:
        """The qubits, in batches, for the quantum channel."""
        states = BASIS_STATES[self.bases, self.bits]
        return [QubitBatch(self.link, s, states[s:s + self.config.batch])
                for s in range(0, self.config.qubits, self.config.batch)]

    def receive(self, msg: ClassicalMessage) -> list[ClassicalMessage]:
        """Handle one message from the receiver; returns the replies."""
        if self.done or not self._accept(msg):
            return []
        p = msg.payload
        if msg.kind == "abort":
            return self._abort(p.get("reason", "the receiver aborted"))
        if msg.kind == "bases":
            bob = unpack_bits(p["bases"], self.config.qubits)
            n_sifted = int(np.sum(bob == self.bases))
            sample = np.zeros(n_sifted, dtype=np.uint8)
            sample[self.rng.choice(n_sifted, round(self.config.sample_fraction * n_sifted), replace=False)] = 1
            self._sift(self.bases, bob, pack_bits(sample))
            self._mine = self.bits[self.sifted]
            return [self._send("sift", bases=pack_bits(self.bases), sample=pack_bits(sample),
                               bits=pack_bits(self._mine[self.sample]))]
        if msg.kind == "estimate":
            if not self._estimate(self._mine[self.sample], unpack_bits(p["bits"], self.result.sample_bits)):
                return []
            self.key = self._mine[~self.sample].copy()
            self._block = first_block_size(self.result.qber, len(self.key))
            return [self._parities()]
        if msg.kind == "query":
            k, start, end = np.asarray(p["ranges"], dtype=np.int64).reshape(-1, 3).T
            answers = ((self._prefixes[k, end] - self._prefixes[k, start]) & 1).astype(np.uint8)
            self.result.leaked_bits += len(answers)
            return [self._send("answer", **{"pass": self._pass, "parities": pack_bits(answers)})]
        if msg.kind == "pass_done":
            if self._pass < PASSES:
                self._block = min(2 * self._block, len(self._kept))
                return [self._parities()]
            seed = self.rng.integers(0, 2, VERIFY_BITS + len(self._kept) - 1, dtype=np.uint8)
            self.result.leaked_bits += VERIFY_BITS
            return [self._send("verify", seed=pack_bits(seed),
                               hash=pack_bits(toeplitz_hash(seed, self._kept, VERIFY_BITS)))]
        if msg.kind == "verified":
            if not p["ok"]:
                return self._abort("error correction left errors (the verification hashes differ)")
            r = self.result
            length = final_length(self.config, r.key_bits, r.sample_bits, r.qber, r.leaked_bits)
            if length < self.config.min_final_bits:
                return self._abort(f"privacy amplification would leave {max(0, length)} bits (< "
                                   f"{self.config.min_final_bits}) at QBER {r.qber:.3f} from {r.key_bits} key bits",
                                   tell=True)
            seed_hex = pack_bits(self.rng.integers(0, 2, length + len(self._kept) - 1, dtype=np.uint8))
            self._finish(seed_hex, length)
            return [self._send("amplify", seed=seed_hex, length=length)]
        return self._abort(f"unexpected classical message {msg.kind!r} from the receiver", tell=True)

    def _parities(self) -> ClassicalMessage:
        self._pass += 1
        seed = int(self.rng.integers(0, 2 ** 63))
        shuffled = self._kept[permutation(seed, len(self._kept))]
        prefix = np.concatenate([[0], np.cumsum(shuffled, dtype=np.int64)])
        self._prefixes = np.vstack([self._prefixes, prefix[None]]) if self._pass > 1 else prefix[None]
        parities = block_parities(shuffled, self._block)
        self.result.leaked_bits += len(parities)
        return self._send("parities", **{"pass": self._pass, "seed": seed, "block": self._block,
                                         "parities": pack_bits(parities)})


class Bb84Bob(_Party):
    """The receiver of link i>j (DER j).

    Parameters
    ----------
    link : (int, int)
        (sender, receiver).
    config : Bb84Config
        Its ``channel_noise`` is applied to every received qubit.
    seed : int
        Run seed; his bases come from default_rng([seed, BOB, i, j]), the outcomes of the
        batch starting at qubit s from default_rng([seed, BOB_OUTCOMES, i, j, s]).
    auth_key : bytes
        The link's pre-shared authentication key.
    """

    role, peer = "bob", "alice"

    def __init__(self, link: tuple[int, int], config: Bb84Config, seed: int, auth_key: bytes):
        super().__init__(link, config, auth_key)
        self.seed = seed
        self.bases = np.random.default_rng([seed, BOB, *self.link]).integers(0, 2, config.qubits, dtype=np.uint8)
        self.bits = np.zeros(config.qubits, dtype=np.uint8)
        self.measured = 0

    def receive(self, msg: ClassicalMessage | QubitBatch) -> list[ClassicalMessage]:
        """Handle a :class:`QubitBatch` or a classical message from the sender; returns the replies."""
        if isinstance(msg, QubitBatch):
            return self._measure(msg)
        if self.done or not self._accept(msg):
            return []
        p = msg.payload
        if msg.kind == "abort":
            return self._abort(p.get("reason", "the sender aborted"))
        if msg.kind == "sift":
            self._sift(self.bases, unpack_bits(p["bases"], self.config.qubits), p["sample"])
            mine = self.bits[self.sifted]
            reply = self._send("estimate", bits=pack_bits(mine[self.sample]))
            if self._estimate(unpack_bits(p["bits"], self.result.sample_bits), mine[self.sample]):
                self.key = mine[~self.sample].copy()
                self._cascade = Cascade(self.key)
            return [reply]
        if msg.kind == "parities":
            self._pass = p["pass"]
            order = permutation(p["seed"], len(self._kept))
            parities = unpack_bits(p["parities"], -(-len(self._kept) // p["block"]))
            self.result.leaked_bits += len(parities)
            self._cascade.start_pass(order, p["block"], parities)
            self._rounds = 0
            return [self._ask()]
        if msg.kind == "answer":
            questions = self._cascade.questions()
            self.result.leaked_bits += len(questions)
            self._cascade.answers(unpack_bits(p["parities"], len(questions)))
            self._rounds += 1
            if self._rounds > MAX_ROUNDS:
                return self._abort(f"error correction did not settle in {MAX_ROUNDS} rounds", tell=True)
            return [self._ask()]
        if msg.kind == "verify":
            self.result.leaked_bits += VERIFY_BITS
            seed = unpack_bits(p["seed"], VERIFY_BITS + len(self._kept) - 1)
            ok = bool(np.array_equal(toeplitz_hash(seed, self._kept, VERIFY_BITS), unpack_bits(p["hash"], VERIFY_BITS)))
            reply = self._send("verified", ok=ok)
            if not ok:
                self._abort("error correction left errors (the verification hashes differ)")
            return [reply]
        if msg.kind == "amplify":
            self._finish(p["seed"], p["length"])
            return []
        return self._abort(f"unexpected classical message {msg.kind!r} from the sender", tell=True)

    def _ask(self) -> ClassicalMessage:
        questions = self._cascade.questions()
        if questions:
            return self._send("query", **{"pass": self._pass, "ranges": questions})
        return self._send("pass_done", **{"pass": self._pass})

    def _measure(self, batch: QubitBatch) -> list[ClassicalMessage]:
        if batch.link != self.link or self.done:
            return []
        states = depolarizing_batch(np.asarray(batch.states), self.config.channel_noise)
        idx = np.arange(batch.start, batch.start + len(states))
        u = np.random.default_rng([self.seed, BOB_OUTCOMES, *self.link, batch.start]).random(len(states))
        self.bits[idx] = (u >= probability_of_zero(states, self.bases[idx])).astype(np.uint8)
        self.measured += len(states)
        if self.measured == self.config.qubits:
            return [self._send("bases", bases=pack_bits(self.bases))]
        return []
