"""The KME's key store without HTTP: the links it serves, the bits it hands out against the project's own pools,
its key IDs, and its refusals (qsdc_ros/kme/store.py)."""

from __future__ import annotations

import threading
import uuid

import pytest

from qsdc_ros.kme.store import KeyStore, KmeRefusal, key_id, pool_source, scenario_sources
from qsdc_ros.otp.pool import KeyPool, pool_rng
from qsdc_ros.otp.supply import scenario_refills
from qsdc_ros.scenario import load_scenario

#: a small pool: four keys of 256 bits per link, no BB84 blocks (the ideal link)
SMALL = {"key_mode": "otp", "key_pool_bits": "1024"}


class Bits:
    """A KeySource over a fixed byte string, available from simulated time ``ready`` (s) on."""

    def __init__(self, data: bytes, ready: float = 0.0):
        self.data, self.ready, self.offset = data, ready, 0

    def available(self, t: float) -> int:
        return 8 * (len(self.data) - self.offset) if t >= self.ready else 0

    def take(self, bits: int) -> bytes:
        out = self.data[self.offset:self.offset + bits // 8]
        self.offset += bits // 8
        return out


def test_the_store_serves_every_directed_link_of_the_graph_both_ways():
    scenario = load_scenario("ac-step-load")
    sources = scenario_sources(scenario)
    expected = {(f"der{i}", f"der{j}") for a, b in scenario.communication_edges for i, j in ((a, b), (b, a))}
    assert set(sources) == expected and len(expected) == 2 * len(scenario.communication_edges)


def test_enc_keys_hands_out_the_links_pool_bits_in_order_and_dec_keys_the_same_to_the_slave():
    scenario = load_scenario("three-node", SMALL)
    s = scenario.settings
    store = KeyStore(scenario_sources(scenario), seed=s.seed)
    first = store.enc_keys("der2", "der3", 2, 128)
    second = store.enc_keys("der2", "der3", 1, 512)
    stream = b"".join(key for _, key in first + second)
    # the pre-shared block 0 of link 2>3 re-drawn from its generator, and a pool of the link built here
    assert stream == pool_rng(s.seed, 2, 3, 0).bytes(96)
    pool = KeyPool(2, 3, s.seed, s.key_pool_bits, scenario_refills(s, 2, 3, scenario.link_lengths))
    assert stream == pool.take(768, 0, "reference").to_bytes(96, "little")
    # the other direction is another pool
    assert store.enc_keys("der3", "der2", 1, 64)[0][1] == pool_rng(s.seed, 3, 2, 0).bytes(8)
    assert store.dec_keys("der3", "der2", [second[0][0], first[1][0], first[0][0]]) == [second[0], first[1], first[0]]
    assert store.held("der2", "der3") == 0


def test_a_link_with_bb84_blocks_serves_their_bits_after_the_pre_shared_ones():
    scenario = load_scenario("three-node", {"key_mode": "otp", "link": "snspd-ull", "fiber_km": "10",
                                            "key_pool_bits": "65536"})
    s, t = scenario.settings, 3.0
    store = KeyStore(scenario_sources(scenario), clock=lambda: t, seed=s.seed, max_key_size=65536)
    pool = KeyPool(1, 2, s.seed, s.key_pool_bits, scenario_refills(s, 1, 2, scenario.link_lengths))
    pool.advance(t)
    assert pool.available > s.key_pool_bits + 8192, "the test needs blocks in by then"
    held = store.status("der1", "der2")["stored_key_count"]
    assert held == pool.available // 256
    keys = store.enc_keys("der1", "der2", 1, 65536) + store.enc_keys("der1", "der2", 1, 8192)
    assert b"".join(k for _, k in keys) == pool.take(65536 + 8192, 0, "reference").to_bytes(9216, "little")


def test_key_ids_are_uuid4_strings_deterministic_for_the_seed_and_the_link():
    def ids(seed, link=("der1", "der2")):
        store = KeyStore({link: Bits(bytes(64))}, seed=seed)
        return [kid for kid, _ in store.enc_keys(*link, 4, 64)]

    a = ids(7)
    assert a == ids(7) and len(set(a)) == 4
    assert not set(a) & set(ids(8)) and not set(a) & set(ids(7, ("der2", "der1")))
    assert all(uuid.UUID(k).version == 4 and str(uuid.UUID(k)) == k for k in a)
    assert a == [key_id(7, "der1", "der2", n) for n in range(4)]


def test_a_request_for_more_than_the_link_holds_is_503_and_takes_nothing():
    data = bytes(range(64))
    store = KeyStore({("der1", "der2"): Bits(data)})
    with pytest.raises(KmeRefusal) as refused:
        store.enc_keys("der1", "der2", 3, 256)
    assert refused.value.status == 503
    assert "768 bits" in refused.value.message and "512 now" in refused.value.message
    assert refused.value.details == [{"held_bits": 512, "asked_bits": 768}]
    assert store.enc_keys("der1", "der2", 2, 256)[0][1] == data[:32]  # the first bits are still the first
    assert store.refused == {503: 1}


def test_the_clock_decides_what_the_link_can_give():
    store = KeyStore({("der1", "der2"): Bits(bytes(32), ready=10.0)}, clock=lambda: 0.0)
    assert store.status("der1", "der2")["stored_key_count"] == 0
    with pytest.raises(KmeRefusal, match="holds 0 now"):
        store.enc_keys("der1", "der2")
    store.set_clock(10.0)
    assert store.status("der1", "der2")["stored_key_count"] == 1
    assert len(store.enc_keys("der1", "der2")[0][1]) == 32


@pytest.mark.parametrize("number, size, words", [
    (1, 12, "multiple of 8"), (0, 256, "number must be"), (1025, 8, "max_key_per_request 1024"),
    (1, 8200, "outside [8, 8192]"), (1, 0, "outside"), (True, 256, "number must be"),
])
def test_a_number_or_size_out_of_bounds_is_400(number, size, words):
    store = KeyStore({("der1", "der2"): Bits(bytes(2048))})
    with pytest.raises(KmeRefusal) as refused:
        store.enc_keys("der1", "der2", number, size)
    assert refused.value.status == 400 and words in refused.value.message
    assert store.sources["der1", "der2"].offset == 0


def test_dec_keys_delivers_each_key_once_and_a_bad_id_refuses_the_whole_request():
    store = KeyStore({("der1", "der2"): Bits(bytes(range(64))), ("der3", "der2"): Bits(bytes(64))})
    (a, ka), (b, kb) = store.enc_keys("der1", "der2", 2, 64)
    (other, _), = store.enc_keys("der3", "der2", 1, 64)
    for ids, status, words in (([a, "1b4e28ba-2fa1-41d2-883f-0016d3cca427"], 400, "unknown or already delivered"),
                               ([a, a], 400, "asked twice"), ([b, other], 401, "issued on link der3>der2"),
                               ([], 400, "no key_ID")):
        with pytest.raises(KmeRefusal) as refused:
            store.dec_keys("der2", "der1", ids)
        assert (refused.value.status, words in refused.value.message) == (status, True), refused.value.message
    assert store.held("der1", "der2") == 2  # nothing was delivered
    assert store.dec_keys("der2", "der1", [b, a]) == [(b, kb), (a, ka)]
    with pytest.raises(KmeRefusal, match="unknown or already delivered") as again:
        store.dec_keys("der2", "der1", [a])
    assert again.value.status == 400
    assert store.counts == {("enc_keys", "der1", "der2"): 1, ("enc_keys", "der3", "der2"): 1,
                            ("dec_keys", "der1", "der2"): 1}
    assert store.key_counts[("dec_keys", "der1", "der2")] == 2
    assert store.refused == {400: 4, 401: 1}


def test_an_sae_of_no_such_link_is_401():
    store = KeyStore({("der1", "der2"): Bits(bytes(64))})
    for call in (lambda: store.status("der3", "der2"), lambda: store.enc_keys("der2", "der1"),
                 lambda: store.dec_keys("der1", "der2", ["x"])):
        with pytest.raises(KmeRefusal) as refused:
            call()
        assert refused.value.status == 401 and "has no link with" in refused.value.message


def test_concurrent_masters_take_disjoint_bits_in_the_order_of_their_ids():
    scenario = load_scenario("three-node", SMALL)
    s = scenario.settings
    pool = KeyPool(1, 2, s.seed, 8192, scenario_refills(s, 1, 2, scenario.link_lengths))
    store = KeyStore({("der1", "der2"): pool_source(pool)}, seed=s.seed)
    got: list[tuple[str, bytes]] = []

    def ask():
        for _ in range(16):
            got.extend(store.enc_keys("der1", "der2", 1, 64))

    threads = [threading.Thread(target=ask) for _ in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(10)
    index = {key_id(s.seed, "der1", "der2", n): n for n in range(128)}
    assert sorted(index[k] for k, _ in got) == list(range(128))
    ordered = b"".join(key for _, key in sorted(got, key=lambda item: index[item[0]]))
    assert ordered == pool_rng(s.seed, 1, 2, 0).bytes(1024)
