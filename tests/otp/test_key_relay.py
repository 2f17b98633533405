"""Key relay through trusted DERs (key_relay=on): a link on a cycle at 300 km, the rest at 10 km, in process.

The pre-shared pool is 20 steps (61 bits of hash key + 20 x 63): the 10 km links get their first BB84 block at
0.098 s (step 10), long before theirs runs out, and every 0.098 s after; the 300 km link 1-2 gets one every
4100 s, so in both directions its pool is dry from step 20. A run of 0.5 s (50 steps) starves it 30 steps
without relay, which is all the effect needs: a bigger pre-shared pool only moves the step it runs dry.
"""

from __future__ import annotations

from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.otp.keyring import otp_link_keys
from qsdc_ros.otp.layout import OtpLayout, copies_per_step
from qsdc_ros.otp.pool import Refill
from qsdc_ros.otp.relay import RelayPlan, clear_relay_plans, relay_plan, trusted_ders
from qsdc_ros.otp.summary import scenario_pools
from qsdc_ros.scenario import load_scenario
from qsdc_ros.scenario.loader import SettingWithoutEffect
from qsdc_ros.schema.errors import ScenarioError
from qsdc_ros.schema.params import PARAMS_DIR

STEP_BITS = OtpLayout(0.0, copies_per_step(0)).bits
PRE_SHARED_STEPS = 20
#: what a pool keeps back for its next block's nine message tags and the wide field's hash key (bits): the steps never
#: take it. The messages over 1024 7-byte words take 127-bit pads, the others 61 (the 10 km blocks of this test,
#: and the 300 km ones: six long messages and three short ones)
FIRST_TAGS = 6 * 127 + 3 * 61 + 127
SETTINGS = {"t_end": "0.5", "key_mode": "otp", "link": "snspd-ull", "fiber_km": "10",
            "key_pool_bits": str(61 + PRE_SHARED_STEPS * STEP_BITS + FIRST_TAGS)}
FAR = (1, 2)


def far_link_scenario(tmp_path: Path, **sets):
    """ac-step-load with the fiber_km table giving link 1-2 300 km (the others: fiber_km=10 km), its load step
    at 0.25 s instead of 10 s (before it, in steady state, a silent link changes nothing)."""
    text = (PARAMS_DIR.parent / "scenarios" / "ac-step-load.yaml").read_text()
    assert "at: 10 s, bus: 5" in text
    text = text.replace("at: 10 s, bus: 5", "at: 0.25 s, bus: 5")
    path = tmp_path / "far-link.yaml"
    path.write_text(text + "fiber_km:\n  \"1-2\": 300 km\n")
    return load_scenario(str(path), {**SETTINGS, **sets})


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("relay")
    clear_relay_plans()
    return {name: run_inproc(far_link_scenario(tmp, **sets), "qsdc-keyed")
            for name, sets in {"off": {}, "on": {"key_relay": "on"},
                               "ample": {"key_pool_bits": str(10 ** 6)}}.items()}


def test_the_far_link_starves_without_relay(runs):
    off = runs["off"]
    assert off.scenario.link_lengths == {FAR: 300.0}
    n = off.scenario.n_steps
    for name, pool in off.key_pools.items():
        far = name in ("1>2", "2>1")
        assert pool["starved_steps"] == (n - PRE_SHARED_STEPS if far else 0), name
        assert (pool["blocks"] == 0) if far else (pool["blocks"] > 0)
    assert not off.key_relay and "key_relay" not in off.summary() and "relayed_steps" not in off.key_pools["1>2"]


def test_with_relay_no_step_starves_and_the_trusted_ders_are_the_paths_inner_nodes(runs):
    on = runs["on"]
    n, edges = on.scenario.n_steps, {frozenset(e) for e in on.scenario.communication_edges}
    assert all(p["starved_steps"] == 0 for p in on.key_pools.values())
    relay = on.summary()["key_relay"]
    assert set(relay["paths"]) == {"1>2", "2>1"}
    inner = set()
    for name, paths in relay["paths"].items():
        i, j = (int(v) for v in name.split(">"))
        for path in paths:
            assert path[0] == i and path[-1] == j and len(set(path)) == len(path)
            assert all(frozenset(hop) in edges for hop in pairwise(path))
            assert frozenset((i, j)) not in {frozenset(h) for h in pairwise(path)}
            inner |= set(path[1:-1])
    assert list(trusted_ders(relay)) == relay["trusted"] == sorted(inner)
    # the shortest way round 1-2 is through a common neighbour of 1 and 2 (here the triangle's third DER)
    common = {v for e in edges if 1 in e for v in e} & {v for e in edges if 2 in e for v in e} - {1, 2}
    assert relay["trusted"] == sorted(common) and all(len(p) == 3 for ps in relay["paths"].values() for p in ps)
    assert relay["relayed_steps"] == 2 * (n - PRE_SHARED_STEPS)
    assert trusted_ders(runs["off"].key_relay) == ()
    # the certificate names them: in its line, its JSON and its assumptions
    security = on.summary()["security"]
    ders = ", ".join(str(d) for d in sorted(inner))
    assert security["trusted"] == sorted(inner) and f"trusts DER(s) {ders}" in security["line"]
    assert f"DER(s) {ders} relay key and are trusted with it" in security["assumptions"]
    assert runs["off"].summary()["security"]["trusted"] == []


def test_every_hop_pays_the_relayed_steps_and_the_far_pool_stays_dry(runs):
    on = runs["on"]
    n = on.scenario.n_steps
    spent: dict[tuple[int, int], int] = {}
    for (der, (i, j)), ledger in on.key_ledgers.items():
        if der != i:
            continue
        for take in ledger:
            if take.purpose.startswith("relay "):
                assert take.step >= PRE_SHARED_STEPS
                spent[(i, j)] = spent.get((i, j), 0) + take.bits
    hops = {}
    for name, paths in on.key_relay["paths"].items():
        relayed = on.key_pools[name]["relayed_steps"]
        assert relayed == n - PRE_SHARED_STEPS
        for path in paths:
            for hop in pairwise(path):
                hops[hop] = hops.get(hop, 0) + relayed * STEP_BITS
    assert spent == hops
    for name, pool in on.key_pools.items():
        i, j = (int(v) for v in name.split(">"))
        assert pool["relay_bits_spent"] == spent.get((i, j), 0)
    for name in ("1>2", "2>1"):  # its own pool paid the hash key and the 20 pre-shared steps, nothing more
        assert on.key_pools[name]["bits_taken"] == 61 + PRE_SHARED_STEPS * STEP_BITS
        assert on.key_pools[name]["bits_left"] == FIRST_TAGS  # the tags of a block that has not come


def test_relayed_pads_restore_the_far_link(runs):
    # exact expectations (shots 0): the keys make no difference, so the relayed run is the run whose pools never
    # ran dry, and the run without relay (link 1-2 silent from step 20, the load step at step 25) is not
    on, off, ample = runs["on"], runs["off"], runs["ample"]
    assert all(p["starved_steps"] == 0 for p in ample.key_pools.values())
    columns = [c for c in on.columns if c.startswith(("f_", "p_", "phi_"))]
    assert columns
    for c in columns:
        assert np.abs(on.columns[c][1:] - ample.columns[c][1:]).max() < 1e-9, c
    assert max(np.abs(off.columns[c][1:] - ample.columns[c][1:]).max() for c in columns) > 1e-9


def test_both_ends_and_the_trusted_der_compute_the_same_plan_apart(tmp_path):
    scenario = far_link_scenario(tmp_path, key_relay="on")
    n = scenario.n_steps
    plans, pads = [], []
    for der in (1, 2, 3):  # each as a process of its own would: nothing cached from another DER
        clear_relay_plans()
        keys = otp_link_keys(scenario, der)
        plans.append(keys.plan)
        streams = [keys.plan.streams[FAR], keys.plan.streams[FAR[::-1]]]
        if der in FAR:
            assert keys.stream(*FAR) is streams[0]
        pads.append([[s.pad(t) for t in range(n)] for s in streams])
        keys.plan.advance(n - 1)
    assert plans[0] is not plans[1] and plans[1] is not plans[2]
    assert pads[0] == pads[1] == pads[2]
    assert all(p is not None for p in pads[0][0] + pads[0][1])
    assert plans[0].relays == plans[1].relays == plans[2].relays
    for link in plans[0].links:
        assert plans[0].streams[link].pool.digest(n) == plans[1].streams[link].pool.digest(n) == \
            plans[2].streams[link].pool.digest(n)
    # what the ROS plant writes (from the scenario alone) is what the DERs drew
    clear_relay_plans()
    alone = scenario_pools(scenario)
    assert alone["key_relay"]["trusted"] == [3] and all(p["starved_steps"] == 0 for p in alone["key_pools"].values())
    assert relay_plan(scenario) is relay_plan(scenario)


def test_relay_changes_nothing_while_every_pool_pays_its_steps_and_cannot_help_when_all_run_dry():
    for bits in (10 ** 5, 61 + 30 * STEP_BITS):  # ample; every pool dry at step 30 (ideal links, no block)
        results = [run_inproc(load_scenario("three-node", {"t_end": "0.5", "key_mode": "otp", "key_relay": relay,
                                                           "key_pool_bits": str(bits)}), "qsdc-keyed")
                   for relay in ("off", "on")]
        off, on = results
        stripped = {name: {k: v for k, v in p.items() if k not in ("relayed_steps", "relay_bits_spent")}
                    for name, p in on.key_pools.items()}
        assert stripped == off.key_pools
        assert all(p["relayed_steps"] == p["relay_bits_spent"] == 0 for p in on.key_pools.values())
        assert on.key_relay == {"trusted": [], "relayed_steps": 0, "paths": {}}
        assert on.key_ledgers == off.key_ledgers
        assert np.array_equal(on.columns["phi_1"], off.columns["phi_1"])


def plan_of(edges, initial_steps=100):
    """A plan over ``edges`` with no BB84 blocks and ``initial_steps`` pre-shared steps per link."""
    links = [link for i, j in edges for link in ((i, j), (j, i))]
    layout = OtpLayout(0.0, copies_per_step(0))
    return RelayPlan(links, 7, 61 + initial_steps * layout.bits, lambda i, j: iter(()), layout, 0.01)


def drain(plan, *edges):
    for i, j in edges:
        for link in ((i, j), (j, i)):
            pool = plan.streams[link].pool
            pool.take(pool.size, -1, "drained by the test")


def test_the_path_is_the_least_of_the_shortest_over_links_that_can_pay():
    # 1-2 direct; 1-5-2 and 1-6-2 (two hops, a tie); 1-4-3-2 (three hops)
    edges = [(1, 2), (1, 5), (5, 2), (1, 6), (6, 2), (1, 4), (4, 3), (3, 2)]
    plan = plan_of(edges)
    drain(plan, (1, 2))
    expected = [(1, 5, 2), (1, 6, 2), (1, 4, 3, 2), None]
    for step, path in enumerate(expected):
        before = {link: s.pool.size for link, s in plan.streams.items()}
        plan.advance(step)
        got = [r.path for r in plan.relays if r.step == step and r.link == (1, 2)]
        assert got == ([] if path is None else [path])
        assert (plan.streams[(1, 2)].pad(step) is None) == (path is None)
        if path is not None:
            back = tuple(reversed(path))
            assert [r.path for r in plan.relays if r.step == step and r.link == (2, 1)] == [back]
            for hop in pairwise(path):  # own step, plus the relay of 1>2
                assert before[hop] - plan.streams[hop].pool.size == 2 * plan.layout.bits
        drain(plan, *(pairwise(path) if path else ()))
    assert plan.streams[(1, 2)].starved == [3]


def test_a_bad_key_relay_is_one_line(capsys):
    from qsdc_ros.cli import main

    assert main(["run", "three-node", "--controller", "qsdc-keyed", "--set", "key_mode=otp",
                 "--set", "key_relay=maybe"]) == 2
    assert capsys.readouterr().err == "qsdc: error: --set: key 'key_relay': 'maybe' is not one of off, on\n"
    with pytest.raises(ScenarioError, match=r"^--set: key 'key_relay': 'maybe' is not one of off, on$"):
        load_scenario("three-node", {"key_relay": "maybe"})
    with pytest.warns(SettingWithoutEffect):
        notes = load_scenario("three-node", {"key_relay": "on"}).notes
    assert notes == [
        "--set: key 'key_relay': has no effect with key_mode=stream: it is a setting of key_mode=otp"]


def test_refills_reach_the_plan_in_time():
    # a block at 0.045 s refills a dry link at step 5: relayed before, its own draw after
    layout = OtpLayout(0.0, copies_per_step(0))
    links = [(1, 2), (2, 1), (1, 3), (3, 1), (2, 3), (3, 2)]

    def refills(i, j):
        return iter([Refill(1, 0.045, 10 * layout.bits)]) if {i, j} == {1, 2} else iter(())

    plan = RelayPlan(links, 3, 61 + 20 * layout.bits, refills, layout, 0.01)
    drain(plan, (1, 2))
    plan.advance(9)
    assert sorted({r.step for r in plan.relays if r.link == (1, 2)}) == [0, 1, 2, 3, 4]
    assert plan.streams[(1, 2)].starved == []


def test_key_relay_with_auto_attempts_is_one_line(capsys):
    from qsdc_ros.cli import main

    assert main(["run", "three-node", "--controller", "qsdc-keyed", "--set", "key_mode=otp", "--set", "key_relay=on",
                 "--set", "copy_attempts=auto", "--set", "link=snspd-ull"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "key_relay" in err and "give copy_attempts a number" in err, err
