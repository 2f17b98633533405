"""copy_attempts=auto: per link the fewest attempts whose miss probability meets copy_miss_target."""

import math

import numpy as np
import pytest

from qsdc_ros.engine.inproc import run_inproc
from qsdc_ros.link.attempts import ATTEMPTS_CAP, auto_attempts, miss_probability, misses_target
from qsdc_ros.link.profiles import load_profile
from qsdc_ros.link.scenario_links import incoming_arrivals, link_attempts, scenario_attempts
from qsdc_ros.otp import otp_link_keys
from qsdc_ros.otp.wegman_carter import KEY_BITS
from qsdc_ros.scenario.loader import SCENARIO_DIR, AttemptsCapped, load_scenario


def _herald(profile: str, km: float) -> float:
    """p1 = eta + (1 - eta) Y0 of one attempt, from the profile's transmittance and dark counts."""
    model = load_profile(profile).at(km)
    eta = model.transmittance
    return eta + (1.0 - eta) * model.dark_count


def _fewest(p: float, target: float) -> int:
    """The least A with (1 - p)^A <= target, by counting up from the closed form's neighbour below."""
    a = max(1, math.floor(math.log(target) / math.log(1.0 - p)) - 2)
    while (1.0 - p) ** a > target:
        a += 1
    return a


@pytest.mark.parametrize("p", [0.9, 0.3, 0.0075356625696610625, 2.4e-3, 1e-5])
@pytest.mark.parametrize("target", [1e-3, 1e-6, 1e-12])
def test_auto_attempts_is_the_fewest_whose_miss_meets_the_target(p, target):
    a = auto_attempts(p, target, ATTEMPTS_CAP)
    assert a == _fewest(p, target)
    assert (1.0 - p) ** a <= target * (1 + 1e-9)
    assert a == 1 or (1.0 - p) ** (a - 1) > target
    assert miss_probability(p, a) == pytest.approx((1.0 - p) ** a, rel=1e-9)


def test_auto_attempts_at_the_edges_and_at_the_cap():
    assert auto_attempts(1.0, 1e-6, 10) == 1 and miss_probability(1.0, 1) == 0.0
    assert auto_attempts(0.0, 1e-6, 10) == 10 and misses_target(0.0, 10, 1e-6)
    # 0.5 per attempt needs 20 attempts for 1e-6 (2^-20 < 1e-6 < 2^-19): a cap of 7 takes 7 and misses
    assert auto_attempts(0.5, 1e-6, ATTEMPTS_CAP) == 20 and auto_attempts(0.5, 1e-6, 7) == 7
    assert misses_target(0.5, 7, 1e-6) and not misses_target(0.5, 20, 1e-6)
    for bad in ((0.5, 0.0, 7), (0.5, 1.0, 7), (0.5, 1e-6, 0), (1.5, 1e-6, 7)):
        with pytest.raises(ValueError):
            auto_attempts(*bad)


def test_every_link_of_a_scenario_gets_the_fewest_attempts_for_its_own_herald_probability():
    sc = load_scenario("ac-step-load", {"link": "snspd-ull", "fiber_km": "100", "copy_attempts": "auto"})
    p = _herald("snspd-ull", 100.0)
    want = _fewest(p, 1e-6)
    assert (1 - p) ** (want - 1) > 1e-6 >= (1 - p) ** want
    chosen = scenario_attempts(sc.settings, sc.communication_edges, sc.link_lengths)
    assert set(chosen.per_link.values()) == {want}
    assert len(chosen.per_link) == 2 * len(sc.communication_edges)
    assert chosen.line() == f"copy attempts (auto, miss \u2264 1e-06 a step): {want} per link"
    # what the quantum controllers of every engine receive: the herald probability of A attempts
    i, j = sc.communication_edges[0]
    arrival = incoming_arrivals(sc.settings, j, [i], sc.link_lengths)[i]
    assert arrival.probability == pytest.approx(1 - (1 - p) ** want, rel=1e-12)
    # a number stays every link's number
    fixed = load_scenario("ac-step-load", {"link": "snspd-ull", "fiber_km": "100", "copy_attempts": "7"})
    assert link_attempts(fixed.settings, i, j) == 7
    assert scenario_attempts(fixed.settings, fixed.communication_edges) is None


def test_a_scenario_with_per_link_lengths_gets_per_link_attempts():
    sc = load_scenario(str(SCENARIO_DIR / "cigre-mv.yaml"), {"link": "snspd-ull", "copy_attempts": "auto",
                                                              "copy_miss_target": "1e-9"})
    chosen = scenario_attempts(sc.settings, sc.communication_edges, sc.link_lengths)
    for i, j in sc.communication_edges:
        km = sc.link_lengths.get(tuple(sorted((i, j))), sc.settings.fiber_km)
        want = _fewest(_herald("snspd-ull", km), 1e-9)
        assert chosen.per_link[i, j] == chosen.per_link[j, i] == want, (i, j, km)
    assert len(set(chosen.per_link.values())) > 1  # the lengths differ, and so do the attempts
    # the otp pools of every DER lay a link's step out with that link's attempts
    for der in (1, 3):
        keys = otp_link_keys(load_scenario(str(SCENARIO_DIR / "cigre-mv.yaml"),
                                           {"link": "snspd-ull", "copy_attempts": "auto", "copy_miss_target": "1e-9",
                                            "key_mode": "otp"}), der)
        for i, j in keys.links:
            assert keys.layout_of(i, j).phase_bits == (2 * chosen.per_link[i, j]).bit_length()


def test_a_link_that_even_the_cap_cannot_serve_is_one_warning_naming_it_and_its_km():
    with pytest.warns(AttemptsCapped) as caught:
        sc = load_scenario("three-node", {"link": "snspd-ull", "fiber_km": "1000", "copy_attempts": "auto"})
    p = _herald("snspd-ull", 1000.0)
    miss = (1 - p) ** ATTEMPTS_CAP
    assert miss > 1e-6
    lines = [str(w.message) for w in caught]
    assert lines[0] == (f"copy_attempts=auto: link 1-2 (1000 km) misses a step's copy with probability {miss:.3g} "
                        f"even at {ATTEMPTS_CAP} attempts, above copy_miss_target 1e-06")
    assert len(lines) == len(sc.communication_edges) and lines == sc.notes


def _run(attempts: str):
    sc = load_scenario("ac-step-load", {"link": "snspd-ull", "fiber_km": "100", "copy_attempts": attempts,
                                        "key_mode": "otp", "shots": "1", "t_end": "2"})
    return sc, run_inproc(sc, "qsdc-keyed")


def test_an_otp_run_with_auto_attempts_misses_no_copy_where_one_attempt_misses_most():
    sc, auto = _run("auto")
    s = auto.summary()
    chosen = scenario_attempts(sc.settings, sc.communication_edges, sc.link_lengths)
    assert s["copy_attempts"] == chosen.as_dict() and s["copy_miss_target"] == 1e-6
    # a silent step needs both twins missed: (1e-6)^2 a step and link, so none in 200 steps on 40 links
    assert not auto.silent_copies
    for link, pool in s["key_pools"].items():
        assert pool["bits_per_step"] == KEY_BITS + (2 * s["copy_attempts"][link]).bit_length()
    sc1, once = _run("1")
    assert "copy_attempts" not in once.summary()
    p = _herald("snspd-ull", 100.0)
    silent = (1 - p) ** 2  # both twins of the step lost, one attempt each
    n = sc1.n_steps * len(once.silent_copies)
    assert len(once.silent_copies) == 2 * len(sc1.communication_edges)
    total = sum(once.silent_copies.values())
    assert abs(total - n * silent) < 6 * math.sqrt(n * silent * (1 - silent)) + len(once.silent_copies)


def test_auto_is_the_run_of_the_number_it_chose_bit_for_bit():
    sets = {"link": "snspd-ull", "fiber_km": "100", "key_mode": "otp", "shots": "1", "t_end": "1"}
    auto = run_inproc(load_scenario("three-node", {**sets, "copy_attempts": "auto"}), "qsdc-keyed")
    (a,) = set(auto.summary()["copy_attempts"].values())
    fixed = run_inproc(load_scenario("three-node", {**sets, "copy_attempts": str(a)}), "qsdc-keyed")
    for name in fixed.columns:
        assert np.array_equal(np.asarray(auto.columns[name]), np.asarray(fixed.columns[name]), equal_nan=True)
    assert auto.summary()["key_pools"] == fixed.summary()["key_pools"]


def test_qsdc_link_shows_the_attempts_auto_chose_per_profile_and_length(tmp_path, capsys):
    import json

    from qsdc_ros.cli import main

    path = tmp_path / "link.json"
    assert main(["link", "--attempts", "auto", "--miss-target", "1e-9", "--profiles", "snspd-ull,ghz-ingaas",
                 "--distances", "10,100", "--json", str(path)]) == 0
    out = capsys.readouterr().out
    rows = json.loads(path.read_text())["rows"]
    assert json.loads(path.read_text())["copy_miss_target"] == 1e-9
    for r in rows:
        want = _fewest(_herald(r["profile"], r["length_km"]), 1e-9)
        assert r["attempts"] == want
        line = next(x for x in out.splitlines() if x.startswith(r["profile"]) and x.split()[1] == f"{r['length_km']:g}")
        assert line.split()[-1] == str(want)
    assert "attempts" in out.splitlines()[0]


def test_the_reach_study_runs_with_auto_attempts_and_shows_what_it_chose():
    from qsdc_ros.engine.link_reach import ReachStudy, reach_row

    row = reach_row("ac-step-load", "qsdc", "snspd-ull", 100.0, 0, "auto", {"t_end": "1"})
    want = _fewest(_herald("snspd-ull", 100.0), 1e-6)
    assert row.attempts == "auto" and row.attempts_chosen == [want, want]
    assert f"| auto ({want}) |" in ReachStudy("ac-step-load", "qsdc", [row], "Hz").markdown()
    fixed = reach_row("ac-step-load", "qsdc", "snspd-ull", 100.0, 0, 1, {"t_end": "1"})
    assert fixed.attempts == 1 and fixed.attempts_chosen == []
    # the expectation at the chosen attempts is the run over copies that (almost) always arrive
    assert row.sharing_spread < fixed.sharing_spread
