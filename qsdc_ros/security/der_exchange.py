"""The BB84 exchanges of one DER before a run, for a transport that carries their messages. No ROS here.

A DER is the sender (:class:`~qsdc_ros.security.bb84.Bb84Alice`) of each of its
outgoing links and the receiver (:class:`~qsdc_ros.security.bb84.Bb84Bob`) of
each incoming one. The transport (the ROS DER node) hands this object what
arrived from a neighbour (:meth:`DerKeyExchange.on_batch`,
:meth:`DerKeyExchange.on_message`) and calls :meth:`DerKeyExchange.poll` now and
then; each returns what to send, as ``(neighbour id, message)`` pairs. What
cannot be used (a malformed batch, a message of another link, a bad tag, a
replay) raises :class:`ExchangeRejected` with a ``reason`` code, as rejected
channel packets do, and the exchange goes on undisturbed.

Start: the receiver of link i>j, once its transport may send (its topics are
matched), sends DER i a signed ``hello`` every :data:`HELLO_PERIOD_S` s until
i's first qubits arrive; the sender starts (sends its qubits) at the first
hello, once its own transport may send. A hello comes from a receiver that
hears the sender already, so nothing the sender sends is lost to a reader that
has not discovered it yet.

On request: a hello carries the receiver's ``session`` (a token of its
process). A hello of a session not seen before, on a link whose exchange has
run, is a neighbour that restarted and lost its keys: the sender runs that
link's exchange again, and its receiver's end of the opposite link too. With
the same seed the exchanges give the same keys, so the restarted DER rejoins
with the keys its neighbours still use (:meth:`DerKeyExchange.take_renewed`
says how each renewal ended).

The outcomes are those of the in-process driver
(:func:`~qsdc_ros.security.key_exchange.exchange_link`) for the same seed: the
state machines are the same, and the receiver's (and an eavesdropper's)
outcomes are drawn per batch, so arrival order does not matter.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from ..quantum.validation import DensityMatrixError, validate_qubit_batch
from .bb84 import Bb84Alice, Bb84Bob, Bb84Config, Bb84Result
from .bb84_messages import KINDS, ClassicalMessage, QubitBatch
from .link_keys import LinkKeys

#: the receiver's request to start (outside the sequence of the protocol's messages)
HELLO = "hello"
#: every message kind a DER accepts on the classical link
ACCEPTED_KINDS = (*KINDS, HELLO)
#: seconds between a receiver's hellos while the sender's qubits have not come
HELLO_PERIOD_S = 0.5
#: the reasons :class:`ExchangeRejected` gives
REASONS = ("wrong_link", "wrong_sender", "bad_tag", "late", "out_of_order", "out_of_range", "duplicate", "size",
           "shape", "not_finite", "not_hermitian", "trace", "not_positive", "undecodable", "unknown_kind")


class ExchangeRejected(ValueError):
    """Something arrived for the exchange that it cannot use; ``reason`` is one of :data:`REASONS`."""

    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


def refusal(reason: str) -> str:
    """Why a link whose exchange aborted has no key (as :class:`LinkKeys` keeps it)."""
    return f"BB84 aborted: {reason}"


class DerKeyExchange:
    """Every BB84 exchange of DER ``der_id``: the sender's end of its outgoing links, the receiver's of the incoming.

    Parameters
    ----------
    der_id : int
    receivers : iterable of int
        The DERs j of the links der_id>j (this DER sends their qubits).
    senders : iterable of int
        The DERs j of the links j>der_id.
    config : Bb84Config
    seed : int
        The run seed (both ends' generators).
    auth : LinkKeys
        Pre-shared secrets; ``auth.auth_key(i, j)`` authenticates the classical messages of link i>j.
    timeout_s : float
        An exchange that has not ended this many seconds (s) after the first poll that may send (or after a
        renewal) aborts.
    session : str
        What this DER's hellos carry: a token of its process, new when it restarts.
    """

    def __init__(self, der_id: int, receivers: Iterable[int], senders: Iterable[int], config: Bb84Config,
                 seed: int, auth: LinkKeys, timeout_s: float = 60.0, session: str = ""):
        self.der_id, self.config, self.timeout_s = der_id, config, float(timeout_s)
        self.seed, self.session = seed, str(session)
        self.alices = {j: Bb84Alice((der_id, j), config, seed, auth.auth_key(der_id, j)) for j in sorted(receivers)}
        self.bobs = {j: Bb84Bob((j, der_id), config, seed, auth.auth_key(j, der_id)) for j in sorted(senders)}
        self.hello_from: set[int] = set()  # receivers that asked to start
        self.started: set[int] = set()  # receivers whose qubits went out
        self.batches: dict[int, set[int]] = {j: set() for j in self.bobs}  # first qubit of each batch received
        self.started_at: float | None = None
        self.last_hello = -math.inf
        self.sessions: dict[int, set[str]] = {}  # by receiver: the sessions its hellos carried
        self.renewing: dict[int, float | None] = {}  # by neighbour: since when its links' exchanges run again

    # --- state ------------------------------------------------------------------------
    @property
    def parties(self) -> list:
        """Every end this DER holds: senders first, then receivers, each by neighbour id."""
        return [*self.alices.values(), *self.bobs.values()]

    @property
    def done(self) -> bool:
        """True once every exchange of this DER ended (with a key or aborted)."""
        return all(p.done for p in self.parties)

    def progress(self) -> tuple[int, int]:
        """(exchanges ended, exchanges) at this DER."""
        return sum(p.done for p in self.parties), len(self.parties)

    def results(self) -> dict[tuple[int, int], Bb84Result]:
        """The outcome at this end of every link, by (sender, receiver)."""
        return {p.link: p.result for p in self.parties}

    def link_keys(self) -> LinkKeys:
        """This DER's link secrets: the final keys of its links; a link whose exchange aborted is refused."""
        secrets = {p.link: p.result.key for p in self.parties if p.result.status == "ok"}
        refused = {p.link: refusal(p.result.reason) for p in self.parties if p.result.status != "ok"}
        return LinkKeys(secrets, refused, "bb84")

    def report(self) -> dict:
        """``{"der": id, "links": {"i>j": {"end": "sender" or "receiver", "qber": ..., "status": ...}}}``: what the
        plant needs for the run's ``keys.json`` and notes (never key material)."""
        links = {}
        for p in self.parties:
            links[f"{p.link[0]}>{p.link[1]}"] = {"end": "sender" if p.role == "alice" else "receiver",
                                                 **p.result.as_dict()}
        return {"der": self.der_id, "links": links}

    # --- what the transport calls ------------------------------------------------------
    def poll(self, now: float, may_send: bool = True) -> list[tuple[int, object]]:
        """Start the senders asked to start, repeat the hellos, abort what ran out of time; what to send.

        Parameters
        ----------
        now : float
            A monotonic clock (s).
        may_send : bool
            False while the transport cannot deliver yet (its endpoints are not matched): nothing happens.
        """
        if not may_send:
            return []
        if self.started_at is None:
            self.started_at = now
        for j, since in self.renewing.items():
            if since is None:
                self.renewing[j] = now
        out: list[tuple[int, object]] = []
        for j in sorted(self.hello_from - self.started):
            self.started.add(j)
            out += [(j, batch) for batch in self.alices[j].start()]
        waiting = [j for j, bob in self.bobs.items() if not self.batches[j] and not bob.done]
        if waiting and now - self.last_hello >= HELLO_PERIOD_S:
            self.last_hello = now
            out += [(j, self._hello(j)) for j in waiting]
        for p in self.parties:
            peer = p.link[1] if p.role == "alice" else p.link[0]
            since = self.renewing.get(peer, self.started_at)  # every entry was set to a time above
            if since is not None and now - since > self.timeout_s:
                p.abort(f"the exchange did not end within {self.timeout_s:g} s (no answer from DER {peer})")
        return out

    def take_renewed(self) -> list[tuple[tuple[int, int], Bb84Result]]:
        """The exchanges run again at a neighbour's request that have ended since the last call: (link, outcome)
        for both links with that neighbour."""
        ended = [j for j in self.renewing
                 if all(p.done for p in (self.alices.get(j), self.bobs.get(j)) if p is not None)]
        out = []
        for j in ended:
            del self.renewing[j]
            out += [(p.link, p.result) for p in (self.alices.get(j), self.bobs.get(j)) if p is not None]
        return out

    def _renew(self, peer: int) -> None:
        """Run the exchanges with DER ``peer`` again (both directions): it restarted and asked to."""
        old = self.alices[peer]
        self.alices[peer] = Bb84Alice(old.link, self.config, self.seed, old.auth_key)
        self.started.discard(peer)
        bob = self.bobs.get(peer)
        if bob is not None:
            self.bobs[peer] = Bb84Bob(bob.link, self.config, self.seed, bob.auth_key)
            self.batches[peer] = set()
        self.renewing[peer] = None

    def on_batch(self, source: int, batch: QubitBatch) -> list[tuple[int, object]]:
        """Qubits that came in on the quantum channel from DER ``source``; the replies.

        Raises
        ------
        ExchangeRejected
            ``wrong_link``, ``late`` (the exchange ended), ``out_of_range`` (not a batch of this exchange's
            layout), ``duplicate``, or the density-matrix defect of a qubit (``not_finite``, ``not_hermitian``,
            ``trace``, ``not_positive``, ``shape``).
        """
        bob = self.bobs.get(source)
        link = tuple(batch.link)
        if bob is None or link != (source, self.der_id):
            raise ExchangeRejected("wrong_link", f"qubits of link {link[0]}>{link[1]} arrived on the link "
                                                 f"{source}>{self.der_id}")
        if bob.done:
            raise ExchangeRejected("late", f"qubits for link {source}>{self.der_id}, whose exchange has ended")
        qubits, size, start = self.config.qubits, self.config.batch, int(batch.start)
        expected = min(size, qubits - start) if 0 <= start < qubits and start % size == 0 else None
        if expected is None or len(batch.states) != expected:
            raise ExchangeRejected("out_of_range", f"a batch of {len(batch.states)} qubits from {start} is not one "
                                                   f"of the {qubits} qubits in batches of {size}")
        if start in self.batches[source]:
            raise ExchangeRejected("duplicate", f"a second batch from qubit {start} on link {source}>{self.der_id}")
        try:
            states = validate_qubit_batch(batch.states)
        except DensityMatrixError as exc:
            raise ExchangeRejected(exc.defect, str(exc)) from None
        self.batches[source].add(start)
        return [(source, m) for m in bob.receive(QubitBatch(link, start, states))]

    def on_message(self, peer: int, msg: ClassicalMessage) -> list[tuple[int, object]]:
        """A classical message from DER ``peer`` (for link peer>me or me>peer); the replies.

        Raises
        ------
        ExchangeRejected
            ``wrong_link``, ``wrong_sender``, ``unknown_kind``, ``bad_tag``, ``late`` (the exchange ended),
            ``out_of_order`` (a replayed or skipped sequence number).
        """
        link = tuple(msg.link)
        party: Bb84Alice | Bb84Bob | None
        if link == (self.der_id, peer):
            party, sender = self.alices.get(peer), "bob"
        elif link == (peer, self.der_id):
            party, sender = self.bobs.get(peer), "alice"
        else:
            party = sender = None
        if party is None:
            raise ExchangeRejected("wrong_link", f"a message of link {link[0]}>{link[1]} arrived from DER {peer}")
        if msg.sender != sender:
            raise ExchangeRejected("wrong_sender", f"a message from {msg.sender!r} on link {link[0]}>{link[1]}, "
                                                   f"where DER {peer} is {sender!r}")
        if msg.kind not in ACCEPTED_KINDS:
            raise ExchangeRejected("unknown_kind", f"message kind {msg.kind!r}")
        if not msg.verify(party.auth_key):
            raise ExchangeRejected("bad_tag", f"{msg.kind!r} #{msg.seq} on link {link[0]}>{link[1]} failed "
                                              f"authentication")
        if msg.kind == HELLO:
            if party.role == "alice":
                session = str(msg.payload.get("session", "")) if isinstance(msg.payload, dict) else ""
                seen = self.sessions.setdefault(peer, set())
                if seen and session not in seen and peer in self.started:  # it restarted: its keys are gone
                    self._renew(peer)
                seen.add(session)
                self.hello_from.add(peer)  # repeats are harmless: a sender starts once per session
                return []
            raise ExchangeRejected("wrong_sender", f"a hello from the sender of link {link[0]}>{link[1]}")
        if party.done:
            raise ExchangeRejected("late", f"{msg.kind!r} #{msg.seq} for link {link[0]}>{link[1]}, whose exchange "
                                           f"has ended")
        if msg.seq != party.expected_seq:
            raise ExchangeRejected("out_of_order", f"{msg.kind!r} #{msg.seq} on link {link[0]}>{link[1]}; the next "
                                                   f"is #{party.expected_seq}")
        try:
            replies = party.receive(msg)
        except (KeyError, ValueError, TypeError, IndexError, AttributeError, OverflowError) as exc:
            # only the authenticated peer can have sent it: the exchange cannot go on
            party.abort(f"malformed {msg.kind!r} message #{msg.seq} from DER {peer}: {type(exc).__name__}: {exc}")
            replies = []
        return [(peer, r) for r in replies]

    def _hello(self, sender: int) -> ClassicalMessage:
        bob = self.bobs[sender]
        return ClassicalMessage(bob.link, "bob", 0, HELLO, {"session": self.session}).sign(bob.auth_key)
