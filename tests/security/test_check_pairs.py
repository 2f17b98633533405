"""Link key streams, check pairs and the attackers' failure rates against the bound.

Statistical margins: every rate is compared with 5 standard errors of its
binomial (or uniform) estimate, so a correct implementation fails with
probability < 1e-6; the seeds are fixed, so the outcome is deterministic.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from qsdc_ros.control.links import IncomingLink, link_pair
from qsdc_ros.eve.detection import attack_failure, failure_rates
from qsdc_ros.eve.intercept_resend import EstimateResend, InterceptResend
from qsdc_ros.security.estimation import CHECK_FAILURE_BOUND
from qsdc_ros.security.keystore import Keystore
from qsdc_ros.security.link_keys import LinkKeys


def draws(stream, n):
    return [stream.draw(step) for step in range(n)]


def test_both_ends_draw_the_same_stream_and_links_differ():
    keys = LinkKeys.pre_shared(5, [(1, 2)])
    a, b = draws(keys.stream(1, 2, 0.1), 50), draws(keys.stream(1, 2, 0.1), 50)
    assert a == b
    assert [d.phase_key for d in a] != [d.phase_key for d in draws(keys.stream(2, 1, 0.1), 50)]
    assert [d.phase_key for d in a] != [d.phase_key for d in draws(LinkKeys.pre_shared(6, [(1, 2)]).stream(1, 2), 50)]


def test_check_steps_and_check_states_have_the_advertised_distribution():
    n, f = 20000, 0.1
    d = draws(LinkKeys.pre_shared(1, [(1, 2)]).stream(1, 2, f), n)
    share = np.mean([x.check for x in d])
    assert abs(share - f) < 5 * math.sqrt(f * (1 - f) / n)
    critical = math.sqrt(-math.log(1e-6 / 2) / (2 * n))  # Kolmogorov-Smirnov at 1e-6
    for values, span in (([x.theta_c for x in d], math.pi), ([x.phi_c for x in d], 2 * math.pi),
                         ([x.phase_key for x in d], 2 * math.pi)):
        u = np.sort(np.asarray(values) / span)
        assert u[0] > 0 and u[-1] < 1
        assert np.max(np.abs(u - np.arange(1, n + 1) / n)) < critical


def test_an_eavesdropper_sees_checks_and_data_with_the_same_moments():
    """Bloch moments of what is on the wire: E[n] = 0, E[n n^T] = diag(1/4, 1/4, 1/2) for data and checks alike."""
    stream, rng = LinkKeys.pre_shared(2, [(1, 2)]).stream(1, 2, 0.5), np.random.default_rng(3)
    seen = {True: [], False: []}
    for step in range(16000):
        rho = link_pair(stream, step, rng.uniform(0, np.pi), 0.8).first  # a fixed data phase, keyed
        seen[stream.draw(step).check].append([2 * rho[1, 0].real, 2 * rho[1, 0].imag, (rho[0, 0] - rho[1, 1]).real])
    for kind, vectors in seen.items():
        v = np.array(vectors)
        se = 5 / math.sqrt(len(v))  # each component and product is bounded by 1
        np.testing.assert_allclose(v.mean(axis=0), 0, atol=se, err_msg=str(kind))
        np.testing.assert_allclose(v.T @ v / len(v), np.diag([0.25, 0.25, 0.5]), atol=se, err_msg=str(kind))


def test_an_honest_channel_never_fails_a_check_and_a_noisy_one_fails_p_over_2():
    assert failure_rates(None, 4000, seed=1)["copy"] == 0.0
    r = failure_rates(None, 20000, seed=1, channel_noise=0.04)
    assert abs(r["copy"] - 0.02) < 5 * math.sqrt(0.02 * 0.98 / 40000)


@pytest.mark.slow
@pytest.mark.parametrize("attacker,analytic", [("measure", 3 / 8), ("estimate", 7 / 32)])
def test_attackers_fail_checks_at_least_as_often_as_the_bound(attacker, analytic):
    pairs = 8000 if attacker == "estimate" else 20000
    r = failure_rates(attacker, pairs, seed=4)
    margin = 5 * math.sqrt(analytic * (1 - analytic) / (2 * pairs))
    assert abs(r["copy"] - analytic) < margin
    assert r["copy"] > CHECK_FAILURE_BOUND - margin
    assert attack_failure(attacker, 0.0) == analytic
    assert attack_failure(attacker, 0.02) == pytest.approx(0.98 * analytic + 0.01)


def test_the_estimate_attacker_resends_identical_twins_that_pass_a_swap_test():
    eve = EstimateResend(seed=1)
    out = eve(0, 1, 2, link_pair(LinkKeys.pre_shared(1, [(1, 2)]).stream(1, 2), 0, 1.0, 0.3))
    assert out.first is out.second
    assert np.trace(out.first @ out.first).real == pytest.approx(1.0)  # pure
    assert eve.summary(1)["swap_test_failure_per_pair"] == pytest.approx(0.0, abs=1e-12)


def test_a_partial_attacker_takes_the_asked_share_of_packets():
    eve, pair = InterceptResend({(1, 2)}, seed=2, fraction=0.1), link_pair(LinkKeys.pre_shared(1, [(1, 2)]).stream(
        1, 2), 0, 1.0, 0.3)
    for step in range(20000):
        eve(step, 1, 2, pair)
        eve(step, 2, 1, pair)  # not her link
    assert abs(eve.intercepted / 20000 - 0.1) < 5 * math.sqrt(0.09 / 20000)
    with pytest.raises(ValueError, match="fraction"):
        InterceptResend(fraction=0.0)


def test_receiver_takes_the_key_off_and_leaves_check_pairs_out():
    keys = LinkKeys.pre_shared(9, [(1, 2)])
    sender, link = keys.stream(1, 2, 0.3), IncomingLink(1, 2, 9, keys.stream(1, 2, 0.3))
    from qsdc_ros.quantum.states import qubit_state

    for step in range(200):
        got = link.accept(step, link_pair(sender, step, 1.1, 0.4))
        if sender.draw(step).check:
            assert got is None
        else:
            np.testing.assert_allclose(got.first, qubit_state(1.1, 0.4), atol=1e-15)
    assert link.listening and not link.raised


def test_link_keys_name_why_a_link_has_none():
    keys = LinkKeys({(1, 2): b"s" * 32}, refused={(2, 1): "BB84 aborted: QBER 0.25"})
    assert keys.usable(1, 2) and not keys.usable(2, 1)
    with pytest.raises(KeyError, match=re.escape("2>1 has no key: BB84 aborted: QBER 0.25")):
        keys.secret(2, 1)
    with pytest.raises(KeyError, match="no key for it"):
        keys.secret(3, 1)
    tags = keys.tag_keystore()
    assert isinstance(tags, Keystore) and tags.key(1, 2) != keys.secret(1, 2) and len(tags.key(1, 2)) == 32
    assert keys.auth_key(1, 2) not in (tags.key(1, 2), keys.secret(1, 2))


def test_broken_keystore_files_are_named(tmp_path):
    from qsdc_ros.scenario import ScenarioError

    bad = tmp_path / "k.yaml"
    for text, key in (("links: {}", "links"), ('links: {"1>2": zz}', "links.1>2"),
                      ('links: {"1>2": abcd}', "links.1>2")):
        bad.write_text(text)
        with pytest.raises(ScenarioError) as info:
            Keystore.load(bad)
        assert info.value.key == key and str(bad) in str(info.value)
