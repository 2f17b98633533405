"""The key pool of a link, its BB84 refills, the one-time-pad draws and the Wegman-Carter tags (pure core)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from qsdc_ros.link.block_messages import block_messages
from qsdc_ros.link.profiles import load_profile
from qsdc_ros.otp.keyring import OtpLinkKeys
from qsdc_ros.otp.layout import OtpLayout, copies_per_step, phase_bits
from qsdc_ros.otp.pool import KeyPool, PoolEmpty, Refill, pool_rng
from qsdc_ros.otp.supply import block_refills
from qsdc_ros.otp.wegman_carter import PRIME, forgery_bound, poly_hash, tag


def reference_bits(seed, link, block, offset, count):
    """Bits of a block re-derived from its generator in one go (independent of how the pool took them)."""
    raw = pool_rng(seed, *link, block).bytes((offset + count + 7) // 8 + 8)
    return (int.from_bytes(raw, "little") >> offset) & ((1 << count) - 1)


def test_the_pool_is_a_fifo_whose_every_bit_is_taken_once_in_order():
    refills = [Refill(1, 0.5, 300), Refill(2, 1.0, 0, "block 2 aborted: QBER 0.25"), Refill(3, 1.5, 1000)]
    pool = KeyPool(1, 2, 7, 100, iter(refills))
    values, rng = [], np.random.default_rng(3)
    with pytest.raises(PoolEmpty):
        pool.take(101, 0, "too much")
    assert pool.size == 100 and not pool.ledger  # a refused take takes nothing
    t = 0.0
    while True:
        t += 0.1
        pool.advance(t)
        n = int(rng.integers(1, 90))
        if n > pool.size:
            if t > 2.0:
                break
            continue
        values.append((pool.take(n, int(10 * t), "test"), n))
    assert pool.added == 1400 and [r.block for r in pool.aborted] == [2]
    # the ledger covers each block from its first bit on, without overlap, in FIFO order
    covered = {}
    for take in pool.ledger:
        assert take.offset == covered.get(take.block, 0)
        covered[take.block] = take.offset + take.bits
    assert covered == {0: 100, 1: 300, 3: pool.taken - 400} and pool.taken + pool.size == 1400
    # the values are the blocks' generator bits, concatenated in the order of the ledger
    k = 0
    for value, n in values:
        expect, shift = 0, 0
        while shift < n:
            take = pool.ledger[k]
            expect |= reference_bits(7, (1, 2), take.block, take.offset, take.bits) << shift
            shift += take.bits
            k += 1
        assert value == expect


def test_blocks_complete_at_the_links_rate_and_an_intercept_resend_aborts_them():
    profile = load_profile("snspd-ull")
    model = profile.at(50.0)
    blocks = list(itertools.islice(block_refills(profile, model, 1, 1, 2), 3))
    period = profile.pulses(model) / model.clock_hz
    assert [b.time_s for b in blocks] == pytest.approx([period, 2 * period, 3 * period])
    expected = profile.finite_key(50.0).result.length  # the bound at the expected counts
    assert all(abs(b.bits - expected) < 0.02 * expected and not b.reason for b in blocks)
    attacked = next(block_refills(profile, model, 1, 1, 2, intercept=0.9))
    assert attacked.aborted and attacked.qber > 0.2 and "aborted" in attacked.reason
    pool = KeyPool(1, 2, 1, 0, block_refills(profile, model, 1, 1, 2, intercept=0.9))
    pool.advance(5 * period)
    assert pool.size == 0 and len(pool.aborted) == 5


def character_sums(b: int) -> np.ndarray:
    """(1/2^b) sum_m exp(2 pi i m d / 2^b) for d = 0 .. 2^b - 1 (an FFT of ones)."""
    return np.fft.fft(np.ones(1 << b)) / (1 << b)


def key_average(n, b):
    """(1/2^b) sum_m exp(i k_m (w - w')), k_m = 2 pi m / 2^b, for every pair of Dicke weights w, w' of n copies:
    the key average of the phase factors of the n-copy density matrix, summed over the keys."""
    w = np.arange(n + 1)
    keys = 2 * np.pi * np.arange(1 << b) / (1 << b)
    return np.exp(1j * np.multiply.outer(keys, w[:, None] - w[None, :])).mean(axis=0)


def twirled_dicke(theta, phi, n, b, average=None):
    """The key average of |psi(theta, phi + k)>^(x n) over k = 2 pi m / 2^b, in the Dicke basis (n + 1 states):
    element (w, w') of |psi(theta, phi + k)>^(x n) is c_w c_w' e^(i (w - w') (phi + k))."""
    w = np.arange(n + 1)
    magnitude = np.sqrt([math.comb(n, int(x)) for x in w]) * np.cos(theta / 2) ** (n - w) * np.sin(theta / 2) ** w
    amp = magnitude * np.exp(1j * w * phi)
    return np.outer(amp, amp.conj()) * (key_average(n, b) if average is None else average)


def twirled_product(theta, phi, n, b):
    """The same average over the full 2^n-dimensional product space (no symmetry used)."""
    rho = np.zeros((1 << n, 1 << n), complex)
    for m in range(1 << b):
        k = phi + 2 * np.pi * m / (1 << b)
        psi = np.array([1.0 + 0j])
        for _ in range(n):
            psi = np.kron(psi, [np.cos(theta / 2), np.exp(1j * k) * np.sin(theta / 2)])
        rho += np.outer(psi, psi.conj())
    return rho / (1 << b)


def test_the_key_average_of_a_steps_copies_is_the_same_for_every_phase():
    phis = np.linspace(0.0, 2 * np.pi, 13)
    thetas = (0.3, 1.1, np.pi / 2, 2.9)
    # every copy count up to 64 in the symmetric subspace, and up to 5 over the full product space
    for n in range(1, 65):
        b = phase_bits(n)
        assert (1 << b) > n >= (1 << (b - 1))
        average = key_average(n, b)
        for theta in thetas:
            ref = twirled_dicke(theta, 0.0, n, b, average)
            assert max(np.abs(twirled_dicke(theta, phi, n, b, average) - ref).max() for phi in phis) <= 1e-12
        if n <= 5:
            ref = twirled_product(1.1, 0.0, n, b)
            assert max(np.abs(twirled_product(1.1, phi, n, b) - ref).max() for phi in phis) <= 1e-12
        if 2 <= n <= 16:  # one bit fewer leaves the phase visible (coherences of w - w' = 2^(b-1) survive)
            short = b - 1
            assert np.abs(twirled_dicke(np.pi / 2, 1.0, n, short) - twirled_dicke(np.pi / 2, 0.0, n, short)).max() \
                > 1e-6
    # larger counts: element (w, w') of the average is c_w c_w' e^(i phi d) S(d), d = w - w', |c| <= 1, so
    # |Delta rho| <= 2 max |S(d)| over 0 < |d| <= n; with 2^b > n every such d is a nonzero residue mod 2^b.
    # Copy counts 2 * shots * attempts up to 2^21 - 1 (shots up to a million): every b up to 21.
    for b in range(1, 22):
        s = character_sums(b)
        assert abs(s[0] - 1.0) < 1e-12 and 2 * np.abs(s[1:]).max() <= 1e-12
    assert phase_bits(copies_per_step(0)) == 2 and phase_bits(copies_per_step(10 ** 4)) == 15


def test_a_step_takes_a_fixed_layout_and_a_check_step_uses_the_same_phase_alphabet():
    layout = OtpLayout(0.1, copies_per_step(0))
    assert (layout.check_bits, layout.theta_bits, layout.phase_bits, layout.pad_bits) == (10, 8, 2, 61)
    assert layout.bits == 81 and layout.check_fraction == round(0.1 * 1024) / 1024
    assert OtpLayout(0.0, 2).bits == 63
    with pytest.raises(ValueError, match="below"):
        OtpLayout(1e-4, 2)
    value = (5 << 0) | (255 << 10) | (3 << 18) | (12345 << 20)
    check, theta_c, phase, pad = layout.fields(value)
    assert check and theta_c == pytest.approx(np.pi * 255.5 / 256) and phase == pytest.approx(1.5 * np.pi)
    assert pad == 12345


def otp_keys(initial_bits=2000, refills=None, check_fraction=0.1):
    return OtpLinkKeys([(1, 2), (2, 1)], 11, initial_bits, lambda i, j: iter(refills or ()), 2, 0.01,
                       check_fraction)


def test_both_ends_draw_the_same_keys_and_starve_on_the_same_steps():
    refills = [Refill(1, 0.5, 2000)]
    sender, receiver = otp_keys(refills=refills).stream(1, 2), otp_keys(refills=refills).stream(1, 2)
    draws = [sender.draw(s) for s in range(100)]
    assert [receiver.draw(s) for s in reversed(range(100))][::-1] == draws  # in any order of asking
    starved = [s for s, d in enumerate(draws) if d is None]
    # 2000 bits, 61 of them the hash key, then 81 bits a step; the block at 0.5 s (step 50) adds 2000
    first = (2000 - 61) // 81
    second = (2000 - 61 - 81 * first + 2000) // 81
    assert starved == list(range(first, 50)) + list(range(50 + second, 100))
    assert sender.pool.ledger == receiver.pool.ledger
    checks = [d for d in draws if d is not None and d.check]
    assert checks and all(d.phi_c in [k * np.pi / 2 for k in range(4)] for d in checks)
    assert all(d.phase_key in [k * np.pi / 2 for k in range(4)] for d in draws if d is not None and not d.check)


def test_wegman_carter_tags_verify_and_reject_forgeries_and_replays():
    rng = np.random.default_rng(5)
    keys = otp_keys(initial_bits=10 ** 5, check_fraction=0.0)
    tags = keys.tag_keystore()
    other = otp_keys(initial_bits=10 ** 5, check_fraction=0.0).tag_keystore()  # the receiver's own pools
    data = bytes(rng.integers(0, 256, 150, dtype=np.uint8))
    good = tags.tag(1, 2, data, 3)
    assert other.verify(1, 2, data, good, 3)
    forged = bytearray(data)
    forged[17] ^= 1
    assert not other.verify(1, 2, bytes(forged), good, 3)
    assert not other.verify(1, 2, data, good, 4)  # replayed as another step: another pad
    assert not other.verify(2, 1, data, good, 3)  # on the other direction: another pool
    assert tags.tag(1, 2, data, 4) != good
    # the tag is the polynomial hash plus the pad mod p; the hash of distinct messages collides rarely
    key = int(rng.integers(0, PRIME))
    hashes = {poly_hash(key, bytes(rng.integers(0, 256, 150, dtype=np.uint8))) for _ in range(2000)}
    assert len(hashes) == 2000 and forgery_bound(150) < 1e-17
    assert tag(key, 0, data) != tag(key, 1, data)


def test_the_keys_count_the_blocks_they_spent_and_the_tags_they_checked():
    keys = otp_keys(initial_bits=500, refills=[Refill(1, 0.05, 0, "block 1 aborted"), Refill(2, 0.1, 3000)],
                    check_fraction=0.0)
    stream = keys.stream(1, 2)
    stream.draw(29)
    pool = stream.pool
    # every bit of block 0 (a FIFO: the first step after block 2 came in ends block 0), then block 2's; block 1
    # added nothing
    assert stream.starved == list(range((500 - 61) // 63, 10))
    assert pool.bits_by_block == {0: 500, 2: pool.taken - 500}
    assert sum(pool.bits_by_block.values()) == pool.taken == sum(t.bits for t in pool.ledger)
    tags, data = keys.tag_keystore(), b"a packet"
    assert tags is keys.tag_keystore()  # one counter for every check of these links
    good = tags.tag(1, 2, data, 12)
    assert tags.verify(1, 2, data, good, 12) and not tags.verify(1, 2, data + b"!", good, 12)
    assert tags.verified == {(1, 2): 2} and keys.digests(29) == {(1, 2): pool.digest(29)}
    assert keys.ledgers() == {(1, 2): pool.ledger}


def test_qsdc_link_consumption_gives_the_spending_and_where_a_profile_stops_sustaining_it(tmp_path, capsys):
    from qsdc_ros.cli import main
    from qsdc_ros.link.profiles import load_profile

    out = tmp_path / "consumption.json"
    assert main(["link", "--consumption", "--profiles", "snspd-ull", "--distances", "10,300", "--dt", "0.01",
                 "--json", str(out)]) == 0
    report = __import__("json").loads(out.read_text())
    spend = {s["name"]: s for s in report["spendings"]}
    assert spend["no checks"]["bits_per_step"] == 61 + phase_bits(2)
    assert spend["shots 1000"]["bits_per_step"] == 61 + phase_bits(2000)
    assert spend["checks 0.1"]["bits_per_s"] == pytest.approx(100 * (61 + 2 + 10 + 8))
    profile = load_profile("snspd-ull")

    def tags(km):  # the nine tags' pads: 127 bits for a message over 1024 7-byte words, 61 for a shorter one
        f = profile.finite_key(km).result
        return sum(127 if m.bytes > 7 * 1024 else 61 for m in block_messages(f.counts, profile.finite, f.leaked_ec,
                                                                              f.length))

    def net(km):  # the finite-key length at the expected counts less the nine tags' pads, per block time
        r = profile.finite_key(km)
        return max(0, r.result.length - tags(km)) / r.block_time_s

    for name, s in spend.items():
        km = report["crossover_km"]["snspd-ull"][name]
        assert net(km - 1.0) > s["bits_per_s"] > net(km + 1.0)
    for row in report["rows"]:
        km = row["length_km"]
        assert row["tag_bits"] == tags(km) and row["key_bps"] == pytest.approx(net(km), rel=1e-12)
        assert row["key_bps"] < row["gross_bps"] == pytest.approx(profile.finite_key(row["length_km"]).per_second)
    assert "Sustainable up to" in capsys.readouterr().out
    assert main(["link", "--consumption", "--check-fraction", "0.0001"]) == 2
    assert "--check-fraction" in capsys.readouterr().err


def test_per_pulse_blocks_add_the_exchanges_own_final_keys_less_their_tags():
    from qsdc_ros.link.perpulse import lossy_exchange
    from qsdc_ros.otp.supply import PERPULSE_BLOCKS, perpulse_refills

    model = load_profile("snspd-ull").at(10.0)
    pulses, initial = 300_000, 20_000
    blocks = list(itertools.islice(perpulse_refills(model, pulses, 3, 1, 2), 3))
    assert blocks[2].time_s == pytest.approx(3 * pulses / model.clock_hz)
    good = [b for b in blocks if not b.aborted]
    assert len(good) >= 2 and all(b.key is not None and 8 * len(b.key) >= b.bits for b in good)
    assert all(b.key is None and b.reason for b in blocks if b.aborted)  # a real exchange may abort
    wide = lambda n: 127 if n > 7 * 1024 else 61  # noqa: E731  (a message's pad bits: its field's)
    for b in blocks:  # a tag for every classical message the exchange sent, both directions
        seed = int(np.random.SeedSequence([3, PERPULSE_BLOCKS, 1, 2, b.block]).generate_state(1)[0])
        sent = lossy_exchange(model, pulses, seed, link=(1, 2)).messages
        assert {sender for sender, _, _ in sent} == {"alice", "bob"}
        assert b.messages == tuple(n for _, _, n in sent) and b.auth_tags == len(sent)
        assert b.auth_bits == sum(wide(n) for _, _, n in sent) and b.net_bits == b.bits - b.auth_bits
    ends = [KeyPool(1, 2, 3, initial, perpulse_refills(model, pulses, 3, 1, 2)) for _ in range(2)]
    taken = []
    for pool in ends:
        pool.advance(blocks[2].time_s)
        key = 127 if any(wide(n) == 127 for b in blocks for n in b.messages) else 0  # the wide field's hash key
        assert pool.size == initial - key + sum(b.net_bits for b in blocks) == pool.added
        taken.append(pool.take(pool.available, 0, "all"))  # all but the next block's tag reserve
    assert taken[0] == taken[1] and ends[0].ledger == ends[1].ledger
    # what the steps take: the bits left of each block, oldest first (the tags took each block's newest bits)
    keys = {b.block: b.key for b in good}
    expected, shift = 0, 0
    for take in (t for t in ends[0].ledger if t.purpose == "all"):
        bits = reference_bits(3, (1, 2), 0, take.offset, take.bits) if take.block == 0 else \
            (int.from_bytes(keys[take.block], "little") >> take.offset) & ((1 << take.bits) - 1)
        expected |= bits << shift
        shift += take.bits
    assert taken[0] == expected and shift == ends[0].taken
