"""The secure reach (issue 29, part 4): the bisections, the steady state's spending, key and ε per hour recomputed
from the counts, and the search over the three constraints with a stand-in for the runs."""

import math

import pytest

from qsdc_ros.engine.certificate import CHANNEL_PACKET_BYTES
from qsdc_ros.engine.link_reach import ReachRow
from qsdc_ros.engine.secure_reach import (
    CRITERIA,
    EPSILON,
    RUN_TOL_KM,
    RUN_TOL_REL,
    SUSTAINABLE,
    TOL_KM,
    first_true,
    first_true_scan,
    last_true,
    last_true_scan,
    profile_reach,
    secure_reach_study,
)
from qsdc_ros.engine.steady_state import EPS_LADDER, LinkUse, choose_epsilon, link_steady_state
from qsdc_ros.link.arrivals import copy_arrival
from qsdc_ros.link.block_messages import block_messages
from qsdc_ros.link.profiles import load_profile
from qsdc_ros.otp.consumption import net_key_rate
from qsdc_ros.otp.wegman_carter import forgery_bound

#: ac-step-load's links: dt 10 ms, exact expectations, no check pairs, 20 links both ways
USE = LinkUse(dt=0.01, shots=0, check_fraction=0.0, miss_target=1e-6, eps_cor=1e-15, links=40)


def counting(boundary):
    calls = []

    def ok(km):
        calls.append(km)
        return km <= boundary
    return ok, calls


@pytest.mark.parametrize("boundary", [0.0, 3.3, 123.456, 999.9])
def test_last_true_finds_the_boundary_of_a_monotone_constraint_within_tolerance(boundary):
    ok, calls = counting(boundary)
    km = last_true(ok, 0.0, 1000.0, 0.1)
    assert km <= boundary < km + 0.1 + 1e-12
    assert len(calls) <= 2 + math.ceil(math.log2(1000.0 / 0.1))  # bisection, not a scan


def test_last_true_at_the_ends_and_with_a_relative_tolerance():
    assert last_true(lambda km: False, 0.0, 10.0, 0.1) is None
    assert last_true(lambda km: True, 0.0, 10.0, 0.1) == 10.0
    km = last_true(lambda km: km <= 400.0, 0.0, 1000.0, 1.0, rel=0.005)
    assert km <= 400.0 < km + max(1.0, 0.005 * km) + 1e-9
    assert first_true(lambda km: km >= 42.0, 0.0, 100.0, 0.1) - 0.1 <= 42.0 <= first_true(
        lambda km: km >= 42.0, 0.0, 100.0, 0.1)
    assert first_true(lambda km: False, 0.0, 1.0, 0.1) is None


def test_the_scans_find_both_edges_of_a_window():
    def window(km):
        return 57.0 <= km <= 213.0
    high, low = last_true_scan(window, 0.0, 1000.0, 5.0, 0.1), first_true_scan(window, 0.0, 1000.0, 5.0, 0.1)
    assert high <= 213.0 < high + 0.1 and low - 0.1 < 57.0 <= low
    assert last_true_scan(lambda km: False, 0.0, 100.0, 5.0, 0.1) is None


def message_pads(messages) -> int:
    """The tags' pads of a block's messages (bits): 127 for one over 1024 7-byte words, 61 for a shorter one."""
    return sum(127 if m.bytes > 7 * 1024 else 61 for m in messages)


def message_forgery(messages) -> float:
    """The summed forgery bounds of their tags: (l + 1)/p over GF(2^61 - 1), or over GF(2^127 - 1) in 15-byte
    words for a long message."""
    return sum(forgery_bound(m.bytes) if m.bytes <= 7 * 1024 else (math.ceil(m.bytes / 15) + 1) / (2 ** 127 - 1)
               for m in messages)


def expected_attempts(profile, km):
    p1 = copy_arrival(profile.at(km)).probability
    return math.ceil(math.log(USE.miss_target) / math.log1p(-p1))


def test_a_link_steady_state_from_the_counts():
    profile, km, eps = load_profile("snspd-ull"), 200.0, 1e-12
    s = link_steady_state(profile, km, USE, eps)
    a = expected_attempts(profile, km)
    assert abs(s.attempts - a) <= 1  # the closed form, up to its rounding
    bits = 61 + (2 * s.attempts).bit_length()  # the pad, and the least b with 2^b > the copies
    assert s.bits_per_step == bits and s.spend_bps == bits / USE.dt
    p = profile.with_epsilon(eps, USE.eps_cor)
    net, _gross, tags, block_s = net_key_rate(p, km)
    assert s.key_bps == pytest.approx(net, rel=1e-12) and s.tag_bits == tags and s.block_s == block_s
    rate = p.finite_key(km)
    f = rate.result
    messages = block_messages(f.counts, rate.params, f.leaked_ec, f.length)
    made = 3600.0 / block_s
    spent = min(made, (3600.0 * bits / USE.dt + made * message_pads(messages)) / f.length)
    per_link = (spent * (eps + USE.eps_cor) + 3600.0 / USE.dt * forgery_bound(CHANNEL_PACKET_BYTES)
                + made * message_forgery(messages))
    assert s.eps_per_hour == pytest.approx(per_link, rel=1e-12)
    assert s.blocks_made_h == pytest.approx(made) and s.blocks_spent_h == pytest.approx(spent)
    demand = link_steady_state(profile, km, LinkUse(**{**USE.__dict__, "supply": "on-demand"}), eps)
    on_demand = 3600.0 * bits / USE.dt / (f.length - tags)
    assert demand.blocks_made_h == demand.blocks_spent_h == pytest.approx(on_demand)
    assert demand.eps_messages_h == pytest.approx(on_demand * message_forgery(messages))


def test_the_chosen_eps_sec_is_the_largest_of_the_ladder_that_meets_the_target():
    profile = load_profile("snspd-ull")
    point = choose_epsilon(profile, 245.0, USE, 1e-9)
    assert point.eps_sec is not None
    for eps in (e for e in EPS_LADDER if e >= point.eps_sec):
        total = USE.links * link_steady_state(profile, 245.0, USE, eps).eps_per_hour
        assert (total <= 1e-9) == (eps == point.eps_sec)
    assert point.eps_per_hour == pytest.approx(sum(point.terms().values()))
    # 10 km makes ~37 000 blocks an hour a link, and every block's message tags count: over GF(2^61 - 1) alone their
    # long messages' bounds exceeded 1e-9 an hour; with those tagged over GF(2^127 - 1) the packets' tags dominate
    near = choose_epsilon(profile, 10.0, USE, 1e-9)
    assert near.eps_sec is not None and near.terms()["message_tags"] < near.terms()["packet_tags"]


def fake_runs(boundary_km, calls=None):
    def run(profile, km, eps_sec):
        if calls is not None:
            calls.append(km)
        met = km <= boundary_km
        return ReachRow(profile, km, 0, "auto", 1e-6 if met else 1.0, 1e-4, [1.0, 0.1, 0.1], 0, met, 0.0, [1, 1])
    return run


def test_the_sustainable_limit_is_where_the_net_key_rate_crosses_the_spending():
    reach = profile_reach("snspd-ull", USE, fake_runs(math.inf), target=1.0)  # eps_sec 1e-9 everywhere
    km = reach.sustainable_km
    p = load_profile("snspd-ull").with_epsilon(1e-9, USE.eps_cor)

    def margin(x):
        return net_key_rate(p, x)[0] - (61 + (2 * expected_attempts(p, x)).bit_length()) / USE.dt
    assert margin(km) >= 0.0 > margin(km + TOL_KM + 1e-9)
    assert reach.km == km and reach.binding == SUSTAINABLE and reach.eps_sec == 1e-9


def test_criteria_bind_below_the_analytic_limits_and_are_bisected_with_few_runs():
    calls = []
    reach = profile_reach("snspd-ull", USE, fake_runs(150.0, calls), target=1.0)
    assert reach.binding == CRITERIA and reach.km <= 150.0 < reach.km + max(RUN_TOL_KM, RUN_TOL_REL * 150.0)
    assert reach.criteria_km == reach.km and len(calls) == len(set(calls)) <= 14
    assert [r.fiber_km for r in reach.runs] == sorted(calls)


def test_no_secure_length_names_the_constraint():
    failing = profile_reach("snspd-ull", USE, fake_runs(-1.0), target=1.0)
    assert failing.km is None and failing.binding == CRITERIA and "0 km" in failing.note
    # the default target: with ghz-ingaas's 207 MB messages tagged over GF(2^127 - 1) its key binds, at >= 100 km
    ghz = profile_reach("ghz-ingaas", USE, fake_runs(math.inf))
    assert ghz.km is not None and ghz.km >= 100.0 and ghz.binding == SUSTAINABLE and ghz.eps_sec is not None
    assert ghz.eps_terms["message_tags"] < 1e-9 and ghz.eps_per_hour <= 1e-9
    assert math.isclose(ghz.km, ghz.sustainable_km) and "sustainable key" in ghz.note
    # a target below the packets' tags alone (1.7e-10 an hour over 40 links) no eps_sec meets: ε binds
    hopeless = profile_reach("ghz-ingaas", USE, fake_runs(math.inf), target=1e-12)
    assert hopeless.km is None and hopeless.binding == EPSILON and hopeless.eps_sec is None
    snspd = profile_reach("snspd-ull", USE, fake_runs(math.inf))
    # and snspd-ull meets the target from 0 km up (over GF(2^61 - 1) its blocks' tags kept it out below 242 km)
    assert snspd.km is not None and snspd.epsilon_from_km == 0.0 and snspd.eps_per_hour <= 1e-9


def test_the_study_writes_json_markdown_and_its_plot(tmp_path):
    study = secure_reach_study(profiles=["snspd-ull"], run=fake_runs(math.inf), target=1.0)
    paths = study.write(tmp_path)
    entry = study.as_dict()["secure_reach"][0]
    assert {"profile", "km", "attempts", "eps_sec", "key_bps", "spend_bps", "eps_per_hour", "binding",
            "criteria_km", "sustainable_km", "epsilon_km"} <= set(entry)
    assert entry["km"] == study.rows[0].km and entry["spend_bps"] <= entry["key_bps"]
    assert "| snspd-ull |" in paths[1].read_text()
    assert study.plot(tmp_path).stat().st_size > 0
