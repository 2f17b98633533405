"""Key relay through trusted DERs (``key_relay = on``): a link whose pool is short draws its step relayed.

Trusted-node relaying, as QKD backbones do: when link i>j's pool cannot pay a
step's :attr:`~qsdc_ros.otp.layout.OtpLayout.bits`, the step's bits are carried
over a path i = v0, v1, ..., vm = j of directed communication links whose pools
can pay them. The relayed key is the first hop's bits k1 (which i and v1 share);
v1 sends k1 XOR k2 to v2 over the classical channel, v2 recovers k1 and sends
k1 XOR k3 on, and so on: every hop spends the step's bits from its own pool
(ledger purpose ``relay i>j``), every intermediate DER learns k1 (it is
*trusted*), and i and j pad the step with k1. The relayed link's own pool is
left as it is (dry).

A relay spends other links' bits, so the pools are no longer independent: what
every pool does is one schedule over the whole graph, :class:`RelayPlan`, a pure
function of the scenario (seed, pre-shared bits, the links' hardware and
lengths, dt), advanced step by step in step order:

1. every pool takes in the blocks completed by t dt;
2. every link whose own pool can pay the step draws it, links in sorted order;
3. every link that could not, in sorted order of (i, j), is relayed over the
   shortest path by hops of links whose pools (as the relays before it in this
   step left them) can pay; among the shortest, the least in the order of the
   node ids (from i on, the smallest next node that is one hop nearer to j);
   no such path: the step is starved.

Both ends of a link and every DER on a path compute the same plan from the
scenario alone, without communicating: :func:`relay_plan` builds it once per
process (cached), and every DER's streams, :func:`~qsdc_ros.otp.summary.run_pools`
and :func:`~qsdc_ros.otp.summary.scenario_pools` read it, so the in-process and
the ROS engines give the same.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping
from functools import lru_cache
from itertools import pairwise
from typing import NamedTuple

from .layout import OtpLayout, copies_per_step
from .pool import KeyPool, Refill
from .stream import KEEP_STEPS, OtpStream
from .supply import scenario_refills
from .wegman_carter import KEY_BITS, PRIME

#: steps a planned stream keeps its draws for: in one process every DER reads the same plan, and one that asks
#: ahead (a DER node: up to 1000 steps, its packets' lead) moves it for all, so the others' steps must stay
PLAN_KEEP_STEPS = 16 * KEEP_STEPS
#: distinct paths listed per relayed link in the summary (the trusted DERs count them all)
MAX_PATHS = 8
#: ledger purpose of a relay's takes: ``relay i>j`` (the relayed link)
RELAY = "relay"

Link = tuple[int, int]


class Relay(NamedTuple):
    """One relayed step: link ``link``'s step ``step`` carried over ``path`` (its nodes, i first, j last)."""

    step: int
    link: Link
    path: tuple[int, ...]


class PlannedStream(OtpStream):
    """Link i>j's stream in a :class:`RelayPlan`: its own pool's draws, or the plan's relays; drawing a step
    moves the whole plan to it."""

    def __init__(self, plan: RelayPlan, pool: KeyPool, layout: OtpLayout, dt: float):
        super().__init__(pool, layout, dt)
        self.plan = plan
        self.keep_steps = PLAN_KEEP_STEPS

    def _draw_next(self) -> None:
        self.plan.advance(self.next_step)


class RelayPlan:
    """The pools and draws of every directed link of a graph, with key relay, in step order.

    Parameters
    ----------
    links : iterable of (int, int)
        The directed communication links.
    seed : int
        Run seed of the pools' bits.
    initial_bits : int
        Pre-shared bits per link.
    refills : callable
        ``refills(source, destination)`` -> iterator of :class:`Refill` in completion order.
    layout : OtpLayout
        What a step takes (the same on every link).
    dt : float
        Control step (s).
    """

    def __init__(self, links: Iterable[Link], seed: int, initial_bits: int,
                 refills: Callable[[int, int], Iterator[Refill]], layout: OtpLayout, dt: float):
        self.links = tuple(sorted(set(links)))
        self.layout, self.next_step = layout, 0
        self.streams: dict[Link, PlannedStream] = {
            (i, j): PlannedStream(self, KeyPool(i, j, seed, initial_bits, refills(i, j)), layout, dt)
            for i, j in self.links}
        self.out: dict[int, list[int]] = {}  # node -> its out-neighbours, sorted
        for i, j in self.links:
            self.out.setdefault(i, []).append(j)
        self.relays: list[Relay] = []  # every relayed step, in order

    def advance(self, step: int) -> None:
        """Draw every link through ``step`` (a step drawn once stays as it is)."""
        while self.next_step <= step:
            self._step(self.next_step)
            self.next_step += 1

    def _step(self, step: int) -> None:
        bits, short, entries = self.layout.bits, [], {}
        for link, stream in self.streams.items():
            pool = stream.pool
            pool.advance(step * stream.dt, step)
            stream.sizes.append(pool.size)
            if pool.available < bits:
                short.append(link)
            else:
                entries[link] = stream._own_entry(step)
        for link in short:
            path = self._path(*link)
            entries[link] = None if path is None else self._relay(step, link, path)
        for link, stream in self.streams.items():
            stream._settle(step, entries[link])

    def _payable(self, link: Link, bits: int) -> bool:
        return self.streams[link].pool.available >= bits

    def _path(self, i: int, j: int) -> tuple[int, ...] | None:
        """The least shortest path i..j over links whose pools can pay a step (the order of the module's rule),
        or None."""
        bits = self.layout.bits
        hops = {j: 0}  # node -> hops to j over payable links, by a search back from j
        queue = deque([j])
        while queue and i not in hops:
            w = queue.popleft()
            for v in self.out.get(w, ()):  # links are both ways: w's out-neighbours are its in-neighbours
                if v not in hops and self._payable((v, w), bits):
                    hops[v] = hops[w] + 1
                    queue.append(v)
        if i not in hops:
            return None
        path = [i]
        while path[-1] != j:
            v = path[-1]
            path.append(min(w for w in self.out[v] if hops.get(w) == hops[v] - 1 and self._payable((v, w), bits)))
        return tuple(path)

    def _relay(self, step: int, link: Link, path: tuple[int, ...]):
        """Spend the step's bits on every hop of ``path``; the first hop's bits are the relayed key."""
        hops = [self.streams[(v, w)].pool for v, w in pairwise(path)]
        purpose = f"{RELAY} {link[0]}>{link[1]}"
        values = [pool.take(self.layout.bits, step, purpose) for pool in hops]
        self.relays.append(Relay(step, link, path))

        def retake() -> int | None:  # the pad spelled p: 61 bits more on every hop, as a pool of its own does
            while all(pool.available >= KEY_BITS for pool in hops):
                values = [pool.take(KEY_BITS, step, purpose) for pool in hops]
                if values[0] != PRIME:
                    return values[0]
            return None

        return self.streams[link].entry_of(values[0], retake)

    def relays_through(self, steps: int) -> list[Relay]:
        """The relays of the steps before ``steps``, the plan drawn through them first."""
        self.advance(steps - 1)
        return [r for r in self.relays if r.step < steps]


def plan_summary(plan: RelayPlan, steps: int) -> tuple[dict, dict[str, dict]]:
    """(``key_relay`` of ``summary.json``, ``"i>j"`` -> its ``relayed_steps`` and ``relay_bits_spent``) through
    ``steps`` steps: the trusted DERs (the intermediate nodes of every path used), the relayed steps and, per
    relayed link, its distinct paths in order of first use (at most :data:`MAX_PATHS`)."""
    relays = plan.relays_through(steps)
    trusted = sorted({v for r in relays for v in r.path[1:-1]})
    paths: dict[str, list[list[int]]] = {}
    relayed = {f"{i}>{j}": 0 for i, j in plan.links}
    for r in relays:
        name = f"{r.link[0]}>{r.link[1]}"
        relayed[name] += 1
        listed = paths.setdefault(name, [])
        if list(r.path) not in listed and len(listed) < MAX_PATHS:
            listed.append(list(r.path))
    per_link = {}
    for (i, j), stream in plan.streams.items():
        spent = sum(t.bits for t in stream.pool.ledger if t.step < steps and t.purpose.startswith(RELAY + " "))
        per_link[f"{i}>{j}"] = {"relayed_steps": relayed[f"{i}>{j}"], "relay_bits_spent": spent}
    return {"trusted": trusted, "relayed_steps": len(relays), "paths": paths}, per_link


def trusted_ders(key_relay: Mapping | None) -> tuple[int, ...]:
    """The DERs a run trusted with relayed key (the intermediate nodes of every relay path), from its
    ``key_relay`` (:attr:`~qsdc_ros.engine.result.RunResult.key_relay`; empty or None without relay): ()."""
    return tuple(int(v) for v in (key_relay or {}).get("trusted", ()))


def relay_plan(scenario) -> RelayPlan:
    """The relay plan of ``scenario`` (``key_relay = on``), built once per process from the scenario alone and
    shared by every DER's keys of it."""
    s = scenario.settings
    edges = tuple(sorted({tuple(sorted(e)) for e in scenario.communication_edges}))
    return _plan(s, edges, tuple(sorted(scenario.link_lengths.items())))


@lru_cache(maxsize=4)
def _plan(settings, edges: tuple[Link, ...], lengths: tuple[tuple[Link, float], ...]) -> RelayPlan:
    table = dict(lengths)
    links = [link for i, j in edges for link in ((i, j), (j, i))]
    return RelayPlan(links, settings.seed, settings.key_pool_bits,
                     lambda i, j: scenario_refills(settings, i, j, table),
                     OtpLayout(settings.check_fraction, copies_per_step(settings.shots, settings.copy_attempts)),
                     settings.dt)


#: forget the cached plans (a test that builds each DER's plan as a process of its own would)
clear_relay_plans = _plan.cache_clear
