"""BB84 on a link: Toeplitz hashing, error correction, QBER with and without Eve, authentication, the driver.

QBER margins: with 32768 qubits about 4100 sifted bits are sampled, so the
estimate's standard error is sqrt(q (1 - q) / 4100): 0.0024 at q = 0.025 and
0.0068 at q = 0.25; the tolerances below (0.01 and 0.03) are over 4 of them.
"""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.eve.intercept_resend import Bb84InterceptResend
from qsdc_ros.scenario import load_scenario
from qsdc_ros.security.bb84 import Bb84Alice, Bb84Bob, Bb84Config, final_length
from qsdc_ros.security.bb84_messages import ClassicalMessage, QubitBatch
from qsdc_ros.security.key_exchange import exchange_keys, exchange_link
from qsdc_ros.security.reconciliation import Cascade, block_parities, permutation
from qsdc_ros.security.toeplitz import toeplitz_hash

KEY = b"k" * 32


def test_toeplitz_hash_is_the_matrix_product():
    rng = np.random.default_rng(1)
    for n, m in ((1, 1), (7, 3), (64, 40), (300, 299)):
        seed, x = rng.integers(0, 2, m + n - 1), rng.integers(0, 2, n)
        t = np.array([[seed[i - j + n - 1] for j in range(n)] for i in range(m)])
        np.testing.assert_array_equal(toeplitz_hash(seed, x, m), t @ x % 2)
    with pytest.raises(ValueError, match="seed bits"):
        toeplitz_hash(np.zeros(3), np.zeros(5), 2)


def test_cascade_corrects_errors_that_come_in_pairs():
    rng = np.random.default_rng(2)
    alice = rng.integers(0, 2, 8000).astype(np.uint8)
    bob = alice.copy()
    bob[rng.choice(8000, 240, replace=False)] ^= 1  # 3 %
    cascade, block, orders = Cascade(bob), 24, []
    for p in range(4):
        orders.append(permutation(100 + p, len(alice)))
        cascade.start_pass(orders[-1], block, block_parities(alice[orders[-1]], block))
        while cascade.questions():  # spans of earlier passes too (backtracking)
            cascade.answers(np.array([alice[orders[k][s:e]].sum() & 1 for k, s, e in cascade.questions()]))
        block *= 2
    assert np.array_equal(alice, bob) and cascade.flipped == 240


@pytest.mark.parametrize("noise", [0.0, 0.01, 0.05])
def test_qber_is_half_the_depolarizing_probability_and_both_ends_share_the_key(noise):
    config = Bb84Config(channel_noise=noise)
    r = exchange_link((1, 2), config, 3, KEY)
    assert r.status == "ok", r.reason
    assert abs(r.qber - noise / 2) < 0.01
    assert 15500 < r.sifted_bits < 17300  # half of 32768, 5 standard errors
    assert r.final_bits == final_length(config, r.key_bits, r.sample_bits, r.qber, r.leaked_bits) >= 256
    assert len(r.key) * 8 == r.final_bits


def test_intercept_resend_on_the_exchange_gives_a_quarter_and_the_link_refuses():
    eve = Bb84InterceptResend({(1, 2)}, seed=5)
    r = exchange_link((1, 2), Bb84Config(), 3, KEY, eve)
    assert abs(r.qber - 0.25) < 0.03 and eve.intercepted == 32768
    assert r.status == "aborted" and r.key is None and "QBER 0.2" in r.reason and "11%" in r.reason
    assert exchange_link((2, 1), Bb84Config(), 3, KEY, eve).status == "ok"  # not her link


def run_with(tamper):
    """An exchange whose classical messages pass through ``tamper(msg) -> msg``; the sender's result."""
    config = Bb84Config(qubits=4096, batch=1024)
    alice, bob = Bb84Alice((1, 2), config, 1, KEY), Bb84Bob((1, 2), config, 1, KEY)
    queue, kinds = deque((bob, m) for m in alice.start()), []
    while queue:
        party, msg = queue.popleft()
        if isinstance(msg, ClassicalMessage):
            kinds.append(msg.kind)
            msg = tamper(msg)
        queue.extend((alice if party is bob else bob, reply) for reply in party.receive(msg))
    return alice.result, bob.result, kinds


def test_the_messages_follow_the_protocol():
    a, b, kinds = run_with(lambda m: m)
    assert a.status == b.status == "ok" and a.key == b.key
    assert kinds[:3] == ["bases", "sift", "estimate"] and kinds[-3:] == ["verify", "verified", "amplify"]
    assert kinds.count("parities") == 4 and kinds.count("pass_done") == 4


def forge(kind):
    def tamper(msg):
        if msg.kind == kind:
            msg.payload = {**msg.payload, "bits": "00" * (len(msg.payload["bits"]) // 2)}
        return msg
    return tamper


@pytest.mark.parametrize("tamper,who", [(forge("sift"), "bob"), (forge("estimate"), "alice")])
def test_a_changed_classical_message_aborts_the_exchange(tamper, who):
    a, b, _ = run_with(tamper)
    victim = a if who == "alice" else b
    assert victim.status == "aborted" and "failed authentication" in victim.reason
    assert a.key is None and b.key is None


def test_a_replayed_message_is_refused():
    config = Bb84Config(qubits=1024, batch=1024)
    bob = Bb84Bob((1, 2), config, 1, KEY)
    alice = Bb84Alice((1, 2), config, 1, KEY)
    (bases,) = bob.receive(alice.start()[0])
    assert len(alice.receive(bases)) == 1
    assert alice.receive(bases) == [] and alice.result.status == "aborted"
    wrong_key = Bb84Alice((1, 2), config, 1, b"x" * 32)
    assert wrong_key.receive(bases) == [] and "authentication" in wrong_key.result.reason
    assert bob.receive(QubitBatch((3, 4), 0, np.zeros((1, 2, 2)))) == []  # not its link


def test_keys_of_a_scenario_feed_a_run_that_controls_like_qsdc():
    scenario = load_scenario("three-node", {"link_keys": "bb84", "bb84_qubits": "8192", "t_end": "2"})
    report = exchange_keys(scenario, Bb84InterceptResend({(1, 2)}, seed=1))
    assert report.results["1>2"].status == "aborted" and report.as_json()["links"]["1>3"]["status"] == "ok"
    keys = report.link_keys()
    assert not keys.usable(1, 2) and "QBER" in keys.refused[(1, 2)]
    refused = run_inproc(scenario, "qsdc-keyed", link_keys=keys)
    assert refused.metrics["final_phase_error"] < 0.5  # DER 2 still hears DER 3
    clean_keys = run_inproc(scenario, "qsdc-keyed")  # link_keys = bb84: exchanged before the run
    plain = run_inproc(load_scenario("three-node", {"t_end": "2"}), "qsdc")
    for name in plain.columns:
        np.testing.assert_allclose(clean_keys.columns[name], plain.columns[name], atol=1e-12, rtol=0)


def _der_exchanges(scenario, eve=None, order_seed=0):
    """Every DER's DerKeyExchange of ``scenario``, their messages carried in a shuffled order (as a transport
    with per-link order only may deliver them); the DERs by id."""
    from qsdc_ros.schema.graph import neighbours
    from qsdc_ros.security.der_exchange import DerKeyExchange
    from qsdc_ros.security.link_keys import LinkKeys

    s, edges = scenario.settings, scenario.communication_edges
    auth = LinkKeys.pre_shared(s.key_seed, edges)
    config = Bb84Config(qubits=s.bb84_qubits, channel_noise=s.channel_noise)
    ids = sorted({i for e in edges for i in e})
    def make(i, session="first"):
        return DerKeyExchange(i, neighbours(edges, i), neighbours(edges, i), config, s.seed, auth,
                              session=session)

    ders = {i: make(i) for i in ids}
    _carry(ders, np.random.default_rng(order_seed), eve)
    return ders, make


def _carry(ders, rng, eve=None, now=0.0):
    """Poll every DER once at time ``now`` (s), then carry their messages (and what they answer) until none is
    left."""
    channels = {}  # (from, to) -> FIFO: each directed pair keeps its order, pairs interleave at random
    for i, der in ders.items():
        for j, m in der.poll(now):
            channels.setdefault((i, j), deque()).append(m)
    while any(channels.values()):
        busy = [k for k, q in channels.items() if q]
        i, j = busy[rng.integers(len(busy))]
        m = channels[i, j].popleft()
        if isinstance(m, QubitBatch):
            replies = ders[j].on_batch(i, eve(m) if eve else m)
        else:
            replies = ders[j].on_message(i, m)
        for k, reply in replies + ders[j].poll(now):
            channels.setdefault((j, k), deque()).append(reply)


@pytest.mark.parametrize("attacked", [False, True])
def test_der_exchanges_in_any_order_give_the_in_process_keys(attacked):
    scenario = load_scenario("three-node", {"bb84_qubits": "4096"})
    eve = (lambda: Bb84InterceptResend({(1, 2)}, seed=scenario.settings.seed)) if attacked else (lambda: None)
    report = exchange_keys(scenario, eve())
    ders, _ = _der_exchanges(scenario, eve(), order_seed=7)
    assert all(d.done for d in ders.values())
    expected = report.link_keys()
    for der in ders.values():
        keys = der.link_keys()
        for link, r in der.results().items():
            assert r.as_dict() == report.results[f"{link[0]}>{link[1]}"].as_dict()
            assert keys.secrets.get(link) == expected.secrets.get(link)
            assert keys.refused.get(link) == expected.refused.get(link)
    assert ("QBER" in expected.refused.get((1, 2), "")) == attacked and len(expected.secrets) == 6 - attacked


def test_a_restarted_der_asks_again_and_both_ends_get_back_the_keys_in_use():
    scenario = load_scenario("three-node", {"bb84_qubits": "4096"})
    ders, make = _der_exchanges(scenario, order_seed=3)
    before = {i: d.link_keys().secrets for i, d in ders.items()}
    for i, j in [(3, 1), (1, 2), (2, 3)]:  # a hello of a session seen before (late, or replayed): nothing again
        assert ders[j].on_message(i, ders[i]._hello(j)) == []
    assert all(d.poll(10.0) == [] and d.take_renewed() == [] for d in ders.values())
    rng = np.random.default_rng(4)
    ders[3] = make(3, session="after restart")
    assert not ders[3].done
    _carry(ders, rng, now=20.0)
    assert ders[3].done and ders[3].link_keys().secrets == before[3]
    for i in (1, 2):  # each ran both of its links with DER 3 again: the same keys; its link with the other: not
        renewed = dict(ders[i].take_renewed())
        assert sorted(renewed) == sorted([(i, 3), (3, i)])
        assert all(r.status == "ok" and r.key == before[i][link] for link, r in renewed.items())
        assert ders[i].link_keys().secrets == before[i] and ders[i].take_renewed() == []


def test_der_exchange_refuses_what_it_cannot_use_and_goes_on():
    from qsdc_ros.security.der_exchange import HELLO, DerKeyExchange, ExchangeRejected
    from qsdc_ros.security.link_keys import LinkKeys

    config = Bb84Config(qubits=2048, batch=1024)
    auth = LinkKeys({(1, 2): b"a" * 32, (2, 1): b"b" * 32})
    bob = DerKeyExchange(2, [], [1], config, 5, auth)
    (hello,) = [m for _, m in bob.poll(0.0)]
    assert hello.kind == HELLO and bob.poll(0.1) == []  # repeated only every HELLO_PERIOD_S
    good = Bb84Alice((1, 2), config, 5, auth.auth_key(1, 2)).start()[0]
    nan = good.states.copy()
    nan[3, 0, 0] = np.nan
    skew = good.states.copy()
    skew[0, 0, 1] += 0.5
    cases = [(3, good, "wrong_link"), (1, QubitBatch((1, 3), 0, good.states), "wrong_link"),
             (1, QubitBatch((1, 2), 512, good.states), "out_of_range"),
             (1, QubitBatch((1, 2), 0, good.states[:10]), "out_of_range"),
             (1, QubitBatch((1, 2), 0, nan), "not_finite"), (1, QubitBatch((1, 2), 0, skew), "not_hermitian"),
             (1, QubitBatch((1, 2), 0, 2 * good.states), "trace")]
    for source, batch, reason in cases:
        with pytest.raises(ExchangeRejected) as exc:
            bob.on_batch(source, batch)
        assert exc.value.reason == reason, (reason, str(exc.value))
    forged = ClassicalMessage((1, 2), "alice", 0, "sift", {}).sign(b"x" * 32)
    for message, reason in [(forged, "bad_tag"), (ClassicalMessage((1, 2), "bob", 0, "sift", {}), "wrong_sender"),
                            (ClassicalMessage((1, 2), "alice", 0, "gossip", {}).sign(auth.auth_key(1, 2)),
                             "unknown_kind"),
                            (ClassicalMessage((1, 2), "alice", 4, "sift", {}).sign(auth.auth_key(1, 2)),
                             "out_of_order")]:
        with pytest.raises(ExchangeRejected) as exc:
            bob.on_message(1, message)
        assert exc.value.reason == reason
    assert bob.on_batch(1, good) == [] and not bob.done  # the exchange goes on
    with pytest.raises(ExchangeRejected, match="second batch"):
        bob.on_batch(1, good)
    assert bob.poll(1.0) == []  # no more hellos once the sender's qubits came
    bob.poll(100.0)  # past the timeout
    assert bob.done and "did not end within 60 s" in bob.results()[(1, 2)].reason
