"""The KME's key store: the key bits of every directed link, the keys issued to masters and held for their slaves.

ETSI GS QKD 014 V1.1.1 names the two ends of a link SAEs (secure application entities): for the directed link
i>j the master SAE ``der<i>`` (the sender, which encrypts) asks for keys with ``enc_keys`` and its slave
``der<j>`` asks for the same keys by their IDs with ``dec_keys``. :class:`KeyStore` answers both from a
:class:`KeySource` per link, which :func:`scenario_sources` builds over the project's own key pools
(:class:`~qsdc_ros.otp.pool.KeyPool`): the KME serves exactly the bits the internal pool of that link holds, in
the same order, by the simulated time its clock gives. A refusal is a :class:`KmeRefusal` carrying the status
code the standard gives it (400, 401, 503).
"""

from __future__ import annotations

import hashlib
import math
import threading
import uuid
from collections import Counter, OrderedDict
from collections.abc import Callable, Iterable, Mapping
from typing import Any, Protocol

from ..otp.pool import KeyPool
from ..otp.supply import scenario_refills

Link = tuple[str, str]

#: the kinds of call :attr:`KeyStore.counts` counts
KINDS = ("status", "enc_keys", "dec_keys")


def sae_id(der: int) -> str:
    """The SAE ID of DER ``der``: ``der<id>``."""
    return f"der{der}"


class KeySource(Protocol):
    """The key bits of one directed link, in order."""

    def available(self, t: float) -> int:
        """Bits the link can give by simulated time ``t`` (s)."""
        ...

    def take(self, bits: int) -> bytes:
        """The next ``bits`` bits (a multiple of 8) as bytes: bit k of the stream is bit k % 8 of byte k // 8."""
        ...


class PoolSource:
    """:class:`KeySource` over a :class:`~qsdc_ros.otp.pool.KeyPool`: its bits in the pool's own order."""

    def __init__(self, pool: KeyPool):
        self.pool = pool

    def available(self, t: float) -> int:
        """Take in the blocks that complete by ``t`` (s); the bits the pool can give (bits).

        An infinite ``t`` (:class:`KeyStore`'s default clock) takes in no block: a link's BB84 makes blocks
        without end, so the pool could never take them all in; it serves what it holds (the pre-shared bits, the
        blocks taken in so far)."""
        if math.isfinite(t):
            self.pool.advance(t)
        return self.pool.available

    def take(self, bits: int) -> bytes:
        """The pool's next ``bits`` bits, written in its ledger as an ``etsi014 key``."""
        return self.pool.take(bits, -1, "etsi014 key").to_bytes(bits // 8, "little")


def pool_source(pool: KeyPool) -> KeySource:
    """The :class:`KeySource` of ``pool``."""
    return PoolSource(pool)


def scenario_sources(scenario) -> dict[Link, KeySource]:
    """(master SAE, slave SAE) -> the source of every directed link of ``scenario``'s communication graph, both
    ways: a fresh :class:`~qsdc_ros.otp.pool.KeyPool` of the link as ``key_mode = otp`` builds it (seed,
    ``key_pool_bits``, the link's BB84 blocks)."""
    s = scenario.settings
    lengths = scenario.link_lengths
    out: dict[Link, KeySource] = {}
    for a, b in scenario.communication_edges:
        for i, j in ((a, b), (b, a)):
            pool = KeyPool(i, j, s.seed, s.key_pool_bits, scenario_refills(s, i, j, lengths))
            out[(sae_id(i), sae_id(j))] = pool_source(pool)
    return out


class KmeRefusal(Exception):
    """A request the KME refuses: :attr:`status` (400 bad request, 401 unauthorized, 503 not enough key now), a
    one-line :attr:`message` and :attr:`details` (JSON objects, possibly none)."""

    def __init__(self, status: int, message: str, details: Iterable[Mapping[str, Any]] = ()):
        super().__init__(message)
        self.status, self.message = status, message
        self.details = [dict(d) for d in details]
        #: whether :attr:`KeyStore.refused` counted it already (the store's own refusals)
        self.counted = False


def key_id(seed: int, master: str, slave: str, index: int) -> str:
    """The UUID (version 4 form) of key ``index`` (from 0) issued on link ``master``>``slave`` under ``seed``."""
    digest = hashlib.sha256(f"etsi014 key_ID;{seed};{master};{slave};{index}".encode()).digest()
    return str(uuid.UUID(bytes=digest[:16], version=4))


class KeyStore:
    """What the KME knows: the links' sources, the keys issued and not yet delivered, the counts.

    Parameters
    ----------
    sources : mapping of (str, str) to KeySource
        (master SAE ID, slave SAE ID) -> that directed link's bits.
    kme_id : str
        This KME's ID (``source_KME_ID`` and ``target_KME_ID``: one KME serves both ends).
    key_size : int
        Default key size (bits).
    min_key_size, max_key_size : int
        Key sizes a request may ask (bits).
    max_key_per_request : int
        Keys one ``enc_keys`` may ask.
    max_key_count : int
        Keys of one link the KME holds for its slave at most (issued, not yet delivered).
    clock : callable
        Simulated time now (s); default infinity: the pools serve what they hold, taking in no block
        (:meth:`PoolSource.available`).
    seed : int
        Seed of the key IDs.
    """

    def __init__(self, sources: Mapping[Link, KeySource], kme_id: str = "qsdc-kme", key_size: int = 256,
                 min_key_size: int = 8, max_key_size: int = 8192, max_key_per_request: int = 1024,
                 max_key_count: int = 100000, clock: Callable[[], float] = lambda: math.inf, seed: int = 0):
        if not (0 < min_key_size <= key_size <= max_key_size) or any(
                n % 8 for n in (min_key_size, key_size, max_key_size)):
            raise ValueError(f"key sizes must be multiples of 8 with 0 < min {min_key_size} <= default {key_size} "
                             f"<= max {max_key_size}")
        self.sources = dict(sources)
        self.kme_id, self.key_size, self.seed = kme_id, key_size, seed
        self.min_key_size, self.max_key_size = min_key_size, max_key_size
        self.max_key_per_request, self.max_key_count = max_key_per_request, max_key_count
        self._clock = clock
        self._lock = threading.Lock()
        self._held: dict[Link, OrderedDict[str, bytes]] = {link: OrderedDict() for link in self.sources}
        self._link_of: dict[str, Link] = {}  # key ID -> its link, while held
        self._issued: Counter[Link] = Counter()  # keys issued per link so far: the next key's index
        #: successful calls per (kind, master, slave), kind one of :data:`KINDS`
        self.counts: Counter[tuple[str, str, str]] = Counter()
        #: keys handed out per (kind, master, slave): by enc_keys to masters, by dec_keys to slaves
        self.key_counts: Counter[tuple[str, str, str]] = Counter()
        #: refused requests per status code
        self.refused: Counter[int] = Counter()

    # --- the clock -----------------------------------------------------------------------------------------------
    def clock(self) -> float:
        """Simulated time now (s)."""
        return self._clock()

    def set_clock(self, t: float | Callable[[], float]) -> None:
        """Set simulated time to ``t`` (s), or the clock to the callable ``t``."""
        if callable(t):
            self._clock = t
        else:
            now = float(t)
            self._clock = lambda: now

    # --- the three calls -----------------------------------------------------------------------------------------
    def status(self, master: str, slave: str) -> dict[str, Any]:
        """The Status of link ``master``>``slave`` (the master asks); KmeRefusal 401 for no such link."""
        with self._lock:
            source = self._source(master, slave, "status")
            stored = source.available(self.clock()) // self.key_size
            self.counts["status", master, slave] += 1
        return {"source_KME_ID": self.kme_id, "target_KME_ID": self.kme_id, "master_SAE_ID": master,
                "slave_SAE_ID": slave, "key_size": self.key_size, "stored_key_count": stored,
                "max_key_count": self.max_key_count, "max_key_per_request": self.max_key_per_request,
                "max_key_size": self.max_key_size, "min_key_size": self.min_key_size, "max_SAE_ID_count": 0}

    def enc_keys(self, master: str, slave: str, number: int = 1, size: int | None = None) -> list[tuple[str, bytes]]:
        """``number`` new keys of ``size`` bits (default :attr:`key_size`) of link ``master``>``slave``, as (key
        ID, key) in the order the link's bits come; held for the slave until it fetches them.

        Raises
        ------
        KmeRefusal
            400 for a number or size out of bounds, 401 for no such link, 503 when the link holds fewer than
            ``number * size`` bits now, or the KME already holds :attr:`max_key_count` of its keys (nothing
            taken).
        """
        size = self.key_size if size is None else size
        with self._lock:
            source = self._source(master, slave, "enc_keys")
            self._check_request(number, size)
            bits, held = number * size, source.available(self.clock())
            if held < bits:
                raise self._refuse(503, f"not enough key on link {master}>{slave}: {number} keys of {size} bits "
                                        f"ask {bits} bits, the link holds {held} now",
                                   [{"held_bits": held, "asked_bits": bits}])
            store = self._held[master, slave]
            if len(store) + number > self.max_key_count:
                raise self._refuse(503, f"the KME holds {len(store)} keys of link {master}>{slave} its slave has "
                                        f"not fetched; {number} more would pass max_key_count "
                                        f"{self.max_key_count}", [{"held_keys": len(store)}])
            out = []
            for _ in range(number):
                kid = key_id(self.seed, master, slave, self._issued[master, slave])
                self._issued[master, slave] += 1
                key = source.take(size)
                store[kid] = key
                self._link_of[kid] = (master, slave)
                out.append((kid, key))
            self.counts["enc_keys", master, slave] += 1
            self.key_counts["enc_keys", master, slave] += number
        return out

    def dec_keys(self, slave: str, master: str, key_ids: Iterable[str]) -> list[tuple[str, bytes]]:
        """The keys ``key_ids`` of link ``master``>``slave`` (the slave asks), in the order asked, as (key ID,
        key); each is delivered once, then forgotten.

        Raises
        ------
        KmeRefusal
            400 for no IDs, a repeated, unknown or already delivered ID; 401 for no such link, or a key issued
            on another link. Any bad ID refuses the whole request: nothing is delivered.
        """
        ids = list(key_ids)
        with self._lock:
            self._source(master, slave, "dec_keys")
            if not ids:
                raise self._refuse(400, "no key_ID asked")
            store = self._held[master, slave]
            seen: set[str] = set()
            for kid in ids:
                if kid in seen:
                    raise self._refuse(400, f"key_ID {kid} asked twice", [{"key_ID": kid}])
                seen.add(kid)
                if kid not in store:
                    if kid in self._link_of:
                        other = "{}>{}".format(*self._link_of[kid])
                        raise self._refuse(401, f"key_ID {kid} was issued on link {other}, not {master}>{slave}",
                                           [{"key_ID": kid}])
                    raise self._refuse(400, f"unknown or already delivered key_ID {kid}", [{"key_ID": kid}])
            out = [(kid, store.pop(kid)) for kid in ids]
            for kid in ids:
                del self._link_of[kid]
            self.counts["dec_keys", master, slave] += 1
            self.key_counts["dec_keys", master, slave] += len(ids)
        return out

    # --- what they share -----------------------------------------------------------------------------------------
    def _source(self, master: str, slave: str, kind: str) -> KeySource:
        """The source of link ``master``>``slave``; 401 when the KME serves no such link."""
        source = self.sources.get((master, slave))
        if source is None:
            caller = master if kind != "dec_keys" else slave
            other = slave if kind != "dec_keys" else master
            raise self._refuse(401, f"{caller} has no link with {other}: no key of link {master}>{slave} is "
                                    f"served here", [{"master_SAE_ID": master, "slave_SAE_ID": slave}])
        return source

    def _check_request(self, number: int, size: int) -> None:
        if isinstance(number, bool) or not isinstance(number, int) or number < 1:
            raise self._refuse(400, f"number must be a whole number >= 1, got {number!r}")
        if number > self.max_key_per_request:
            raise self._refuse(400, f"number {number} is over max_key_per_request {self.max_key_per_request}")
        if isinstance(size, bool) or not isinstance(size, int) or size % 8:
            raise self._refuse(400, f"size must be a whole number of bits, a multiple of 8, got {size!r}")
        if not self.min_key_size <= size <= self.max_key_size:
            raise self._refuse(400, f"size {size} is outside [{self.min_key_size}, {self.max_key_size}] bits")

    def _refuse(self, status: int, message: str, details: Iterable[Mapping[str, Any]] = ()) -> KmeRefusal:
        """A refusal, counted (the caller raises it)."""
        self.refused[status] += 1
        refusal = KmeRefusal(status, message, details)
        refusal.counted = True
        return refusal

    def count_refusal(self, status: int) -> None:
        """Count a refusal the server made itself (a request it could not read, an unknown path)."""
        with self._lock:
            self.refused[status] += 1

    def held(self, master: str, slave: str) -> int:
        """Keys of link ``master``>``slave`` issued and not yet fetched by its slave."""
        with self._lock:
            return len(self._held.get((master, slave), ()))

    def summary(self) -> str:
        """One line of counts: calls and keys by kind, refusals by status."""
        with self._lock:
            calls = {k: sum(n for (kind, _, _), n in self.counts.items() if kind == k) for k in KINDS}
            keys = {k: sum(n for (kind, _, _), n in self.key_counts.items() if kind == k) for k in KINDS[1:]}
            refused = ", ".join(f"{n}x{code}" for code, n in sorted(self.refused.items())) or "none"
            held = sum(len(store) for store in self._held.values())
        return (f"{calls['status']} status, {calls['enc_keys']} enc_keys ({keys['enc_keys']} keys), "
                f"{calls['dec_keys']} dec_keys ({keys['dec_keys']} keys), {held} keys held; refused: {refused}")
