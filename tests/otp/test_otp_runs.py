"""Runs in key_mode=otp, in process: every pool bit used once, starvation left out and counted, refills."""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.link.block_messages import MESSAGES, UNTIL_DECISION
from qsdc_ros.otp.layout import OtpLayout, copies_per_step
from qsdc_ros.otp.wegman_carter import KEY_BITS
from qsdc_ros.scenario import load_scenario
from qsdc_ros.schema.errors import ScenarioError

SHORT = {"t_end": "1", "key_mode": "otp"}


def first_block_cost(km: float) -> int:
    """What authenticating the first snspd-ull block at ``km`` takes (bits), the most over the run's links: its
    nine tags' pads (127 bits for a message over 1024 7-byte words, 61 for a shorter one) and the wide field's
    hash key (127 bits), from the block's message lengths."""
    from qsdc_ros.link.profiles import load_profile
    from qsdc_ros.otp.supply import block_refills

    profile, scenario = load_profile("snspd-ull"), load_scenario("ac-step-load")
    links = [link for i, j in scenario.communication_edges for link in ((i, j), (j, i))]
    firsts = [next(block_refills(profile, profile.at(km), scenario.settings.seed, *link)) for link in links]
    return max(sum(127 if n > 7 * 1024 else 61 for n in b.messages) for b in firsts) + 127


@pytest.fixture(scope="module")
def otp_runs():
    """ac-step-load for 1 s in otp mode: a pre-shared pool that runs dry at step 40 (ideal link, no refill), one
    that lasts, and pools of 50 and 40 steps (beside the first block's tags) refilled by snspd-ull at 50 km
    (sustainable) and at 300 km (not)."""
    step_bits = OtpLayout(0.0, copies_per_step(0)).bits
    dry = 61 + 40 * step_bits
    settings = {"dry": {"key_pool_bits": dry}, "ample": {"key_pool_bits": 10 ** 6},
                # the first block comes at 0.415 s (step 42): the pool has to last that long, and then pay its tags
                "near": {"key_pool_bits": dry + 10 * step_bits + first_block_cost(50.0), "link": "snspd-ull",
                         "fiber_km": 50},
                # the steps leave the first block's tags in the pool (its reserve), though that block is ~4 000 s away
                "far": {"key_pool_bits": dry + first_block_cost(300.0), "link": "snspd-ull", "fiber_km": 300}}
    return {name: run_inproc(load_scenario("ac-step-load", {**SHORT, **{k: str(v) for k, v in s.items()}}),
                             "qsdc-keyed") for name, s in settings.items()}


def test_every_pool_bit_is_used_once_and_both_ends_take_the_same(otp_runs):
    result = otp_runs["dry"]
    by_link = defaultdict(dict)
    for (der, link), ledger in result.key_ledgers.items():
        by_link[link][der] = ledger
    edges = load_scenario("ac-step-load").communication_edges
    assert set(by_link) == {link for i, j in edges for link in ((i, j), (j, i))}
    for (i, j), ends in by_link.items():
        assert set(ends) == {i, j} and ends[i] == ends[j]  # the same bits, in the same order, at both ends
        used = defaultdict(set)
        for take in ends[i]:
            bits = set(range(take.offset, take.offset + take.bits))
            assert not used[take.block] & bits  # no bit twice
            used[take.block] |= bits
        assert used[0] == set(range(61 + 40 * 63))  # the hash key, then 40 steps: the whole pre-shared pool
        steps = [t.step for t in ends[i] if t.purpose == "step"]
        assert steps == list(range(40))


def test_a_starved_step_leaves_the_link_out_and_is_counted(otp_runs):
    dry, ample = otp_runs["dry"], otp_runs["ample"]
    n = dry.scenario.n_steps
    assert all(p["starved_steps"] == n - 40 for p in dry.key_pools.values())
    assert all(p["starved_steps"] == 0 for p in ample.key_pools.values())
    summary = dry.summary()
    assert summary["key_pools"]["1>2"]["starved_steps"] == n - 40
    sizes = np.array(dry.key_pool_sizes["1>2"])
    assert len(sizes) == n and (sizes[40:] < 63).all() and (sizes[:40] >= 63).all()
    # until the pool runs dry the keys make no difference (exact expectations); then the links fall silent
    # the keys make no difference to the trajectory (exact expectations), nor, in steady state, silent links
    assert np.abs(dry.columns["phi_1"][1:] - ample.columns["phi_1"][1:]).max() < 1e-9
    assert np.isfinite(dry.columns["f_1"][1:]).all()


def test_blocks_refill_the_pool_at_a_sustainable_distance_and_not_at_an_unsustainable_one(otp_runs):
    near, far = otp_runs["near"], otp_runs["far"]
    n = near.scenario.n_steps
    assert all(p["starved_steps"] == 0 and p["blocks"] > 0 and p["bits_added"] > p["pre_shared_bits"]
               for p in near.key_pools.values())
    # every block paid its nine tags; what the pool holds is what came in less what the steps took
    assert all(p["blocks_aborted"] == 0 and p["auth_tags"] == len(MESSAGES) * p["blocks"]
               and KEY_BITS * p["auth_tags"] < p["auth_bits"] < 127 * p["auth_tags"] and p["message_key_bits"] == 127
               and p["bits_left"] == p["bits_added"] - p["bits_taken"]
               for p in near.key_pools.values())
    assert all(p["starved_steps"] == n - 40 and p["blocks"] == 0 for p in far.key_pools.values())


def test_the_ros_plants_pools_equal_the_in_process_engines_with_tags_charged(otp_runs):
    from qsdc_ros.otp.summary import scenario_pools

    near = otp_runs["near"]
    pools = scenario_pools(near.scenario)  # what the ROS plant writes, from the scenario alone
    assert pools["key_pools"] == near.key_pools and pools["key_pool_sizes"] == near.key_pool_sizes
    assert all(p["auth_tags"] > 0 for p in pools["key_pools"].values())


def test_an_intercept_resend_on_the_key_exchange_aborts_every_block():
    result = run_inproc(load_scenario("three-node", {"t_end": "0.5", "key_mode": "otp", "link": "snspd-ull",
                                                     "fiber_km": "10", "key_pool_intercept": "0.8",
                                                     "key_pool_bits": "3000"}), "qsdc-keyed")
    pools = result.key_pools.values()
    # an aborted block adds nothing but pays the tags of the five messages it exchanged before its decision
    assert all(p["blocks"] > 0 and p["blocks_aborted"] == p["blocks"] and p["auth_tags"] > 0
               and p["auth_tags"] % UNTIL_DECISION == 0 and KEY_BITS * p["auth_tags"] < p["auth_bits"]
               and p["bits_added"] == 3000 - p["auth_bits"] - p["message_key_bits"] for p in pools)
    assert all("aborted" in reason for p in pools for reason in p["aborted"])


def test_otp_refuses_what_it_cannot_run():
    from qsdc_ros.engine.factory import UnsupportedController

    with pytest.raises(UnsupportedController, match="key_mode = otp"):
        run_inproc(load_scenario("three-node", {"key_mode": "otp", "t_end": "0.1"}), "qsdc")
    with pytest.raises(ScenarioError, match="link_keys"):
        run_inproc(load_scenario("three-node", {"key_mode": "otp", "link_keys": "bb84", "t_end": "0.1"}),
                   "qsdc-keyed")
    with pytest.raises(ScenarioError, match="block-level"):
        run_inproc(load_scenario("three-node", {"key_mode": "otp", "key_blocks": "per-pulse", "link": "gys",
                                                "key_pool_intercept": "0.5", "t_end": "0.1"}), "qsdc-keyed")
    with pytest.raises(ScenarioError, match="2\\^-10"):
        run_inproc(load_scenario("three-node", {"key_mode": "otp", "check_fraction": "0.0002", "t_end": "0.1"}),
                   "qsdc-keyed")


@pytest.mark.parametrize("sets, notes", [
    ({"key_pool_bits": "1000", "key_blocks": "per-pulse"},
     ["--set: key 'key_pool_bits': has no effect with key_mode=stream: it is a setting of key_mode=otp",
      "--set: key 'key_blocks': has no effect with key_mode=stream: it is a setting of key_mode=otp"]),
    ({"key_mode": "otp", "key_pool_bits": "1000", "key_block_pulses": "5000", "key_pool_intercept": "0.1"},
     ["--set: key 'key_block_pulses': has no effect with link=ideal: no BB84 block refills the key pools (they hold "
      "the pre-shared bits only)",
      "--set: key 'key_pool_intercept': has no effect with link=ideal: no BB84 block refills the key pools (they hold "
      "the pre-shared bits only)"]),
    ({"key_mode": "otp", "link": "gys", "key_block_pulses": "5000", "key_pool_intercept": "0.1"}, []),
])
def test_an_otp_setting_without_effect_is_one_warning_line(sets, notes):
    assert load_scenario("three-node", sets).notes == notes


def test_copy_attempts_size_the_pads_on_the_ideal_link_so_otp_has_no_note_of_them():
    from qsdc_ros.otp.keyring import otp_link_keys

    once, thrice = (load_scenario("three-node", {"key_mode": "otp", "copy_attempts": a}) for a in ("1", "3"))
    assert not thrice.notes
    assert otp_link_keys(thrice, 1).layout.bits > otp_link_keys(once, 1).layout.bits
