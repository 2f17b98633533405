"""The key-manager part of a DER node (``key_source = etsi014``): its SAE client, and the key batches it agrees
with its neighbours.

The DER is the SAE ``der<i>`` of an ETSI GS QKD 014 KME (the run's own, :mod:`.kme_node`, or the one its
``kme`` file names). Its one-time-pad pools (:class:`~qsdc_ros.otp.delivered.DeliveredPool`) hold what the KME
gave, and the two ends of link i>j fill theirs with the same keys, in the same order, from the same step:

1. the sender DER i (the link's master SAE: it encrypts) asks ``enc_keys`` for slave ``der<j>`` and publishes the
   batch's key_IDs on ``/qsdc/kme/keys/der<i>_to_der<j>`` (``{"seq", "key_IDs"}``);
2. the receiver DER j asks ``dec_keys`` of master ``der<i>`` for those IDs and, holding the keys, publishes on
   ``/qsdc/kme/acks/der<i>_to_der<j>`` the first step it proposes for them (``{"seq", "first_step"}``): the
   next step it would draw on the link plus ``kme_lead_steps``;
3. the sender takes the proposal (or, if it already drew that step, its own next one), puts the batch into its
   pool from that step and confirms it (``{"seq", "first_step"}`` on the keys topic);
4. the receiver puts the batch into its pool from the confirmed step. Until then it draws no step at or past
   its proposal: its step waits, as for a neighbour's packet, and a packet of such a step is held.

The first batch of every link (seq 0) is usable from the start (``first_step = -1``, the Wegman-Carter hash key
included); a DER announces ready once the first batches of all its links are in. The sender keeps
``kme_prefetch_steps`` steps of key fetched ahead of the steps it draws (it asks again once half of them are
used). The HTTP calls run on a thread of
their own (an asyncio loop), never in a step's callback; their results come back to the node's executor, whose
timer takes them (every 50 ms). A KME that fails (down, slow, 503) is asked again every :data:`RETRY_S`, each failure
counted; the pools meanwhile drain and steps starve (counted by the streams, as with the model's pools).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import math
import queue
import threading
import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

from std_msgs.msg import String

from ...kme.client import KmeError, SaeClient
from ...kme.config import KmeFile
from ...otp.delivered import Batch, DeliveredPool
from ...otp.wegman_carter import KEY_BITS

#: seconds between the tries of a KME call that failed
RETRY_S = 0.2
#: a failing KME call is logged at most once per this period (s) per kind
FAILURE_LOG_PERIOD_S = 5.0
#: the run's own KME's file, relative to the run's output folder (:mod:`.kme_node` writes it)
OWN_KME_FILE = Path("kme") / "kme.yaml"


class ClientThread:
    """An asyncio loop on a thread of its own, where the SAE client's calls run; what they return is queued for
    the node's executor (its timer drains the queue: rclpy's events executor has no guard conditions)."""

    def __init__(self, client: SaeClient):
        self.client = client
        self.results: queue.Queue = queue.Queue()
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, name="kme-client", daemon=True)
        self.thread.start()

    def call(self, what: tuple, make_call, tries: int | None = None) -> None:
        """Run ``make_call()`` (a coroutine's maker) on the loop, again every :data:`RETRY_S` while it fails (at
        most ``tries`` times, or until it succeeds); queue ``(what, result)`` once it succeeded and
        ``(what, KmeError)`` after every failure."""
        async def attempt():
            n = 0
            while True:
                n += 1
                try:
                    result = await make_call()
                except KmeError as exc:
                    self._put(what, exc)
                    if tries is not None and n >= tries:
                        return
                    await asyncio.sleep(RETRY_S)
                    continue
                self._put(what, result)
                return
        asyncio.run_coroutine_threadsafe(attempt(), self.loop)

    def _put(self, what: tuple, result) -> None:
        self.results.put((what, result))

    async def _shut_down(self) -> None:
        calls = [task for task in asyncio.all_tasks() if task is not asyncio.current_task()]
        for task in calls:
            task.cancel()
        await asyncio.gather(*calls, return_exceptions=True)
        await self.client.close()

    def stop(self) -> None:
        """Cancel the calls under way, close the client's session and stop the loop (at most 3 s)."""
        if not self.loop.is_running():
            return
        with contextlib.suppress(Exception):  # a session that will not close goes with the loop
            asyncio.run_coroutine_threadsafe(self._shut_down(), self.loop).result(timeout=1.0)
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(timeout=2.0)
        if not self.thread.is_alive():
            self.loop.close()


class DerKme:
    """The SAE ``der<i>`` of the DER node ``node``: fills the pools of its links from the KME.

    Parameters
    ----------
    node : DerNode
        Its ``der_id``, ``publisher``, ``subscription``, timer and logger are used.
    plan : RunPlan
    name : str
        The DER's node in the plan.
    scenario : Scenario
        ``kme``, ``kme_key_bits``, ``kme_prefetch_steps`` and ``kme_lead_steps`` come from its settings.
    link_keys : OtpLinkKeys
        The DER's keys, whose pools are :class:`~qsdc_ros.otp.delivered.DeliveredPool`.
    out_dir : str or Path, optional
        The run's output folder (where the run's own KME writes its file).
    """

    def __init__(self, node, plan, name: str, scenario, link_keys, out_dir=None):
        s = scenario.run_settings
        self.node, self.der_id, self.link_keys = node, node.der_id, link_keys
        self.sae = f"der{self.der_id}"
        self.key_bits, self.prefetch, self.lead = s.kme_key_bits, s.kme_prefetch_steps, s.kme_lead_steps
        #: a dry step waits for keys on the way this long (s), as for a neighbour's packet; not in a real-time run
        self.wait_s = 0.0 if plan.lockstep.realtime else plan.lockstep.neighbour_timeout
        if s.kme:
            self.file_path = Path(s.kme)
        elif out_dir is not None:
            self.file_path = Path(out_dir) / OWN_KME_FILE
        else:
            raise ValueError("key_source=etsi014 without a kme file needs the run's output folder (--out DIR)")
        self.pools: dict[tuple[int, int], DeliveredPool] = link_keys.pools
        self.keys_pubs: dict[int, Any] = {}  # destination -> the keys topic of link me>j (I am its master)
        self.ack_pubs: dict[int, Any] = {}  # source -> the acks topic of link i>me (I am its slave)
        for topic in plan.writes(name):
            if topic.kind == "kme_keys":
                self.keys_pubs[topic.link.destination] = node.publisher(topic)
            elif topic.kind == "kme_acks":
                self.ack_pubs[topic.link.source] = node.publisher(topic)
        for topic in plan.reads(name):
            if topic.kind == "kme_keys":
                node.subscription(topic, lambda msg, i=topic.link.source: self.on_keys(i, msg))
            elif topic.kind == "kme_acks":
                node.subscription(topic, lambda msg, j=topic.link.destination: self.on_ack(j, msg))
        # as master (links me>j): batches fetched and announced, waiting for the receiver's word
        self.announced: dict[int, dict[int, tuple]] = defaultdict(dict)
        self.fetched_bits: Counter[int] = Counter()  # bits fetched or being fetched, per destination
        self.fetching: set[int] = set()
        self.next_seq: Counter[int] = Counter()  # per destination
        self.seen: dict[tuple[int, int], set[str]] = defaultdict(set)  # link -> every key_ID it had: none twice
        self.refused_keys = 0  # keys of another size, repeated or unknown IDs: never used
        # as slave (links i>me): IDs to fetch in order, keys held until confirmed, and the steps proposed for them
        self.to_fetch: dict[int, list[tuple[int, list[str]]]] = defaultdict(list)
        self.held: dict[int, dict[int, tuple]] = defaultdict(dict)
        self.proposed: dict[int, dict[int, int]] = defaultdict(dict)
        self.held_packets: list[tuple[int, Any]] = []
        self.dry_word: dict[int, int | None] = {}  # source -> its latest "dry from step d" not followed by a batch
        self.dry_said: dict[int, int | None] = {}  # destination -> the step this DER said its link is dry from
        self.exhausted: set[int] = set()  # destinations whose KME said it holds no more key (503)
        self.waiting_since: float | None = None  # a dry step began to wait for keys on the way
        self.failures: Counter[str] = Counter()  # by call and status
        self.refused_messages = 0
        self._failure_lines: dict[str, float] = {}
        self.client: ClientThread | None = None

    # --- start ------------------------------------------------------------------------------
    def poll(self) -> bool:
        """Start the client once the KME file is there; True once the first batch of every link is in."""
        if self.client is None:
            if not self.file_path.is_file():
                return False
            self._start()
        return all(pool.delivered > 0 for pool in self.pools.values())

    def _start(self) -> None:
        kme = KmeFile.load(self.file_path)
        cert, key = kme.cert_of(self.sae)
        self.client = ClientThread(SaeClient(kme.url_of(self.sae), kme.ca_cert, cert, key))
        self.node.get_logger().info(f"SAE {self.sae} of the KME at {kme.url_of(self.sae)}")
        for j in sorted(self.keys_pubs):
            self._fetch(j)
        for i in sorted(self.to_fetch):  # announced before this DER was an SAE
            if self.to_fetch[i]:
                self._fetch_ids(i)

    def starting(self) -> str:
        """What the DER still waits for, as a phrase."""
        if self.client is None:
            return f"the KME file {self.file_path}"
        missing = sorted(f"{i}>{j}" for (i, j), pool in self.pools.items() if pool.delivered == 0)
        return f"the first keys of link(s) {', '.join(missing)} from the KME"

    # --- as master --------------------------------------------------------------------------
    def _step_bits(self, j: int) -> int:
        return self.link_keys.layout_of(self.der_id, j).bits

    def _next_step(self, i: int, j: int) -> int:
        """The next step the DER draws on link i>j (0 before its stream exists)."""
        stream = self.link_keys.streams.get((i, j))
        return 0 if stream is None else stream.next_step

    def _fetch(self, j: int) -> None:
        """Once fewer than half of ``kme_prefetch_steps`` steps of link me>j are fetched ahead, ask for keys up to
        ``kme_prefetch_steps`` steps ahead (a batch every half of them, not one at every step)."""
        if j in self.fetching or self.client is None:
            return
        step, bits = self._next_step(self.der_id, j), self._step_bits(j)
        if self.fetched_bits[j] >= KEY_BITS + (step + self.prefetch // 2) * bits:
            return
        missing = KEY_BITS + (step + self.prefetch) * bits - self.fetched_bits[j]
        number = math.ceil(missing / self.key_bits)
        seq = self.next_seq[j]
        self.next_seq[j] += 1
        self.fetching.add(j)
        self.client.call(("enc", j, seq, number), lambda: self._enc_keys(f"der{j}", number))

    async def _enc_keys(self, slave: str, number: int):
        """``number`` keys for ``slave``; when the KME holds fewer (503), the ones it holds (its status says how
        many), so that a link's last keys are served too."""
        assert self.client is not None
        client = self.client.client
        try:
            return await client.enc_keys(slave, number, self.key_bits)
        except KmeError as exc:
            if exc.status != 503:
                raise
            stored = int((await client.status(slave)).get("stored_key_count", 0))
            if not 0 < stored < number:
                raise
            return await client.enc_keys(slave, stored, self.key_bits)

    def after_step(self) -> None:
        """A step is done: fetch ahead on the links this DER sends on."""
        for j in self.keys_pubs:
            self._fetch(j)

    def _bad_keys(self, link: tuple[int, int], keys) -> str | None:
        """Why ``keys`` cannot be used on ``link`` (a size other than asked, a key_ID twice or seen before), or
        None; the IDs of good keys are remembered."""
        ids = [k for k, _ in keys]
        sizes = sorted({8 * len(key) for _, key in keys} - {self.key_bits})
        if sizes:
            return f"keys of {sizes[0]} bits, not the {self.key_bits} asked for"
        if len(set(ids)) < len(ids) or self.seen[link] & set(ids):
            return f"key_ID {next(k for k in ids if k in self.seen[link] or ids.count(k) > 1)} given again"
        self.seen[link] |= set(ids)
        return None

    def _refuse_keys(self, link: tuple[int, int], count: int, why: str) -> None:
        self.refused_keys += count
        self.node.reject(f"/qsdc/kme/keys/der{link[0]}_to_der{link[1]}", "bad_kme_keys",
                         f"{count} keys from the KME refused, never used: {why}")

    def _on_enc(self, j: int, seq: int, number: int, keys) -> None:
        self.fetching.discard(j)
        self.exhausted.discard(j)
        why = self._bad_keys((self.der_id, j), keys)
        if why is not None:
            self._refuse_keys((self.der_id, j), len(keys), why)
            self._fetch(j)
            return
        self.fetched_bits[j] += 8 * sum(len(k) for _, k in keys)
        self.announced[j][seq] = tuple(keys)
        self.keys_pubs[j].publish(String(data=json.dumps({"seq": seq, "key_IDs": [k for k, _ in keys]})))

    def on_ack(self, j: int, msg: String) -> None:
        """The receiver of link me>j holds batch ``seq`` and proposes its first step: take it (or the next step
        this DER draws, if it drew the proposed one already), fill the pool, confirm."""
        topic = f"/qsdc/kme/acks/der{self.der_id}_to_der{j}"
        try:
            word = json.loads(msg.data)
            seq = int(word["seq"])
            refused = str(word["refused"]) if "refused" in word else None
            proposed = int(word["first_step"]) if refused is None else 0
        except (ValueError, KeyError, TypeError) as exc:
            self._refuse(topic, f"malformed acknowledgement: {exc}")
            return
        keys = self.announced[j].pop(seq, None)
        if keys is None:
            self._refuse(topic, f"acknowledges batch {seq}, not announced")
            return
        if refused is not None:  # the receiver could not take it: used by neither end, fetched again
            self.fetched_bits[j] -= 8 * sum(len(k) for _, k in keys)
            self._refuse_keys((self.der_id, j), len(keys), f"DER {j} refused batch {seq}: {refused}")
            self._fetch(j)
            return
        pool = self.pools[self.der_id, j]
        first = -1 if pool.delivered == 0 else max(proposed, self._next_step(self.der_id, j))
        self.pools[self.der_id, j].deliver(Batch(seq, first, keys))
        self.keys_pubs[j].publish(String(data=json.dumps({"seq": seq, "first_step": first})))
        self.dry_said[j] = None
        self._fetch(j)
        self.node.resume()  # a step that waited for these keys goes on

    # --- as slave ---------------------------------------------------------------------------
    def on_keys(self, i: int, msg: String) -> None:
        """The sender of link i>me announced a batch's key_IDs (fetch them), or confirmed its first step."""
        topic = f"/qsdc/kme/keys/der{i}_to_der{self.der_id}"
        try:
            word = json.loads(msg.data)
            if "dry_from" in word:
                self.dry_word[i] = int(word["dry_from"])
                self._release()
                return
            seq = int(word["seq"])
            if "key_IDs" in word:
                ids = [str(k) for k in word["key_IDs"]]
            else:
                first = int(word["first_step"])
        except (ValueError, KeyError, TypeError) as exc:
            self._refuse(topic, f"malformed message: {exc}")
            return
        if "key_IDs" in word:
            if len(set(ids)) < len(ids) or self.seen[i, self.der_id] & set(ids):
                self._nack(i, seq, "a key_ID given again")
                return
            self.to_fetch[i].append((seq, ids))
            if len(self.to_fetch[i]) == 1 and self.client is not None:
                self._fetch_ids(i)
            return
        keys = self.held[i].pop(seq, None)
        if keys is None or self.proposed[i].pop(seq, None) is None:
            self._refuse(topic, f"confirms batch {seq}, which this DER does not hold")
            return
        self.pools[i, self.der_id].deliver(Batch(seq, first, keys))
        self.dry_word[i] = None
        self._release()

    def _fetch_ids(self, i: int) -> None:
        seq, ids = self.to_fetch[i][0]
        assert self.client is not None  # the caller checked
        self.client.call(("dec", i, seq, len(ids)), lambda: self.client.client.dec_keys(f"der{i}", ids))

    def _nack(self, i: int, seq: int, why: str) -> None:
        """Refuse batch ``seq`` of link i>me (counted); its sender drops it."""
        self._refuse_keys((i, self.der_id), 1, f"batch {seq}: {why}")
        self.ack_pubs[i].publish(String(data=json.dumps({"seq": seq, "refused": why})))

    def _on_dec(self, i: int, seq: int, keys) -> None:
        self.to_fetch[i].pop(0)
        why = self._bad_keys((i, self.der_id), keys)
        if why is not None:
            self._nack(i, seq, why)
            if self.to_fetch[i]:
                self._fetch_ids(i)
            return
        self.held[i][seq] = tuple(keys)
        step = self._next_step(i, self.der_id)
        stream = self.link_keys.streams.get((i, self.der_id))
        dry = self.pools[i, self.der_id].dry_step(step, self.link_keys.layout_of(i, self.der_id).bits,
                                                  KEY_BITS if stream is None else 0)
        # kme_lead_steps from now, but no later than the step the pool runs dry at: the sender then never starves
        # a step while the batch waits
        first = -1 if self.pools[i, self.der_id].delivered == 0 and not self.proposed[i] else \
            min(step + self.lead, dry)
        self.proposed[i][seq] = first
        self.ack_pubs[i].publish(String(data=json.dumps({"seq": seq, "first_step": first})))
        if self.to_fetch[i]:
            self._fetch_ids(i)

    def _dry(self, i: int, j: int, step: int) -> bool:
        """True when link i>j's pool cannot pay the steps up to ``step`` not drawn yet with the batches it holds
        for them (its Wegman-Carter hash key first, before its stream exists)."""
        stream = self.link_keys.streams.get((i, j))
        first = 0 if stream is None else stream.next_step
        if step < first:
            return False
        pool = self.pools[i, j]
        have = pool.size + sum(b.bits for b in pool.waiting if b.first_step <= step)
        return have < (step - first + 1) * self.link_keys.layout_of(i, j).bits + (KEY_BITS if stream is None else 0)

    def pending(self, step: int, source: int | None = None) -> bool:
        """True while this DER may not draw ``step`` on the link from ``source`` (or from any neighbour): a batch
        it proposed a first step for at most ``step`` is not confirmed, or its pool is dry there and its sender
        has not said whether keys come (drawing now could take other bits than the sender did)."""
        for i in [source] if source is not None else list(self.ack_pubs):
            if any(first <= step for first in self.proposed.get(i, {}).values()):
                return True
            if self.ready_links and self._dry(i, self.der_id, step) and not self._said_dry(i, step):
                return True
        return False

    def _said_dry(self, i: int, step: int) -> bool:
        """DER ``i`` said its link to this DER is dry from ``step`` or before (and no batch came since)."""
        dry = self.dry_word.get(i)
        return dry is not None and dry <= step

    def waiting_for(self, step: int) -> str:
        """What keeps ``step`` from being drawn, as a phrase ("" when nothing)."""
        out = []
        for i in sorted(self.ack_pubs):
            proposed = sorted(s for s, first in self.proposed.get(i, {}).items() if first <= step)
            if proposed:
                out.append(f"DER {i}'s confirmation of batch(es) {proposed} of link {i}>{self.der_id}")
            elif self._dry(i, self.der_id, step) and not self._said_dry(i, step):
                out.append(f"DER {i}'s next batch of link {i}>{self.der_id}, or its word that none comes")
        return "; ".join(out)

    @property
    def ready_links(self) -> bool:
        """Every link's first batch is in (before, the DER is not ready and draws nothing)."""
        return all(pool.delivered > 0 for pool in self.pools.values())

    def holds_back(self, step: int) -> bool:
        """True while this DER must not send step ``step`` yet: a link it sends on is dry there and keys are on the
        way (fetched, or asked for of a KME that does not answer), for at most the neighbour timeout of a
        lockstep run (never in a real-time run). Once it sends, it tells each such receiver the link is dry from
        this step (its stream starves it)."""
        dry = [j for j in sorted(self.keys_pubs) if self._dry(self.der_id, j, step)]
        if not dry:
            self.waiting_since = None
            return False
        coming = [j for j in dry if (j in self.fetching and j not in self.exhausted) or self.announced[j]]
        if coming and self.wait_s > 0:
            now = time.monotonic()
            self.waiting_since = self.waiting_since or now
            if now - self.waiting_since < self.wait_s:
                return True
        waited = 0.0 if self.waiting_since is None else time.monotonic() - self.waiting_since
        self.waiting_since = None
        for j in dry:
            if self.dry_said.get(j) is None:
                self.dry_said[j] = step
                self.keys_pubs[j].publish(String(data=json.dumps({"dry_from": step})))
                why = "keys on the way did not come" if j in coming else "no keys on the way"
                self.node.get_logger().warning(f"link {self.der_id}>{j} dry from step {step} ({why}; waited "
                                               f"{waited:.2f} s): its steps starve until the next batch")
        return False

    def hold(self, source: int, msg) -> None:
        """Keep a packet of a pending step until its batch is confirmed."""
        self.held_packets.append((source, msg))

    def _release(self) -> None:
        packets, self.held_packets = self.held_packets, []
        for source, msg in packets:
            self.node.on_link(source, msg)
        self.node.try_step()

    # --- results of the calls ---------------------------------------------------------------
    def drain(self) -> None:
        """Handle what the client's calls returned (on the node's executor: its timer calls this)."""
        if self.client is None:
            return
        while True:
            try:
                (kind, peer, seq, number), result = self.client.results.get_nowait()
            except queue.Empty:
                return
            if isinstance(result, KmeError):
                self._failed(kind, peer, result)
            elif kind == "enc":
                self._on_enc(peer, seq, number, result)
            else:
                self._on_dec(peer, seq, result)

    def _failed(self, kind: str, peer: int, exc: KmeError) -> None:
        if kind == "enc" and exc.status == 503:
            self.exhausted.add(peer)  # the KME holds no more key for the link now: no step waits for it
        what = f"{'enc_keys' if kind == 'enc' else 'dec_keys'} {exc.status or 'unreachable'}"
        self.failures[what] += 1
        now = time.monotonic()
        if now - self._failure_lines.get(what, -math.inf) >= FAILURE_LOG_PERIOD_S:
            self._failure_lines[what] = now
            self.node.get_logger().warning(f"KME call failed ({self.failures[what]} so far): {exc}; asking again "
                                           f"every {RETRY_S:g} s")

    def _refuse(self, topic: str, detail: str) -> None:
        self.refused_messages += 1
        self.node.reject(topic, "bad_kme_message", detail)

    def values(self) -> dict[str, int]:
        """Counts for the DER's status."""
        return {"kme_batches_in": sum(p.delivered for p in self.pools.values()),
                "kme_call_failures": sum(self.failures.values()), "kme_bad_messages": self.refused_messages,
                "kme_keys_refused": self.refused_keys}

    def report(self) -> None:
        """Log the batches each link took in and the calls that failed (read by tests and users)."""
        batches = {f"{i}>{j}": pool.delivered for (i, j), pool in sorted(self.pools.items())}
        self.node.get_logger().info(f"KME batches: {json.dumps(batches)}; failed calls: "
                                    f"{json.dumps(dict(sorted(self.failures.items())))}; keys refused: "
                                    f"{self.refused_keys}")

    def stop(self) -> None:
        if self.client is not None:
            self.client.stop()
