"""Authentication charged: every classical message of a BB84 block takes a Wegman-Carter tag from the link's pool."""

from __future__ import annotations

import itertools
import math

import pytest

from qsdc_ros.link.block import block_rng, simulate_block
from qsdc_ros.link.profiles import load_profile
from qsdc_ros.otp.pool import KeyPool
from qsdc_ros.otp.summary import pool_summaries
from qsdc_ros.otp.supply import block_refills

P61, P127 = (1 << 61) - 1, (1 << 127) - 1
SHORT = 1024 * 7  # bytes: a message up to 1024 7-byte words is tagged over GF(2^61 - 1), a longer one over 2^127 - 1
HASH_KEY = 127  # the wide field's hash key, taken once, with the first long message's tag
HEADER = 16


def pad_bits(length: int) -> int:
    """A fresh pad per tag, of its field's bits; the hash keys are the link's, reused."""
    return 127 if length > SHORT else 61


def bound(length: int) -> float:
    """(l + 1)/p: l the message's words (7 bytes over 2^61 - 1, 15 over 2^127 - 1)."""
    return (math.ceil(length / 15) + 1) / P127 if length > SHORT else (math.ceil(length / 7) + 1) / P61


def tag_bits(block) -> int:
    """What block ``block``'s messages' tags take (bits), from their lengths."""
    return sum(pad_bits(n) for n in block.messages)


def expected_message_bits(counts, params, leaked, length):
    """The payload bits of the nine messages, from the block's counts (the table of link/block_messages.py)."""
    n_x, n_z = sum(counts.n_x), sum(counts.n_z)
    d = math.ceil((n_x + n_z) / (params.basis_x ** 2 + (1 - params.basis_x) ** 2))
    gap = math.ceil(math.log2(counts.pulses / d)) + 2
    return [d * (gap + 1),  # detections: gaps and B's bases
            d,  # sifting: A's bases
            2 * (n_x + n_z),  # intensities of the sifted pulses
            n_z,  # test bits (Z, all revealed)
            9 * 64 + 8,  # estimate: nine counts and the decision
            math.ceil(leaked),  # syndrome
            math.ceil(math.log2(2 / params.eps_cor)) + 64,  # verification hash and its seed
            8,  # verified
            n_x + length - 1 + 64]  # Toeplitz seed and the final length


def first_blocks(km=50.0, n=3, intercept=0.0):
    profile = load_profile("snspd-ull")
    return profile, list(itertools.islice(block_refills(profile, profile.at(km), 1, 1, 2, intercept), n))


def test_a_blocks_net_key_is_its_gross_less_its_tags():
    profile, blocks = first_blocks()
    model = profile.at(50.0)
    for b in blocks:
        result = simulate_block(model, profile.finite, int(profile.pulses(model)), block_rng(1, 1, 2, b.block))
        f = result.finite
        lengths = [HEADER + -(-bits // 8)
                   for bits in expected_message_bits(f.counts, profile.finite, f.leaked_ec, result.final_bits)]
        assert b.bits == result.final_bits > 0 and not b.aborted  # the gross: the finite-key length
        assert b.messages == tuple(lengths) and b.auth_tags == 9
        assert [n > SHORT for n in lengths] == [True, True, True, True, False, True, False, False, True]
        wide = sum(pad_bits(n) for n in lengths)
        assert b.auth_bits == wide == 6 * 127 + 3 * 61 and b.net_bits == result.final_bits - wide < b.bits
        # the sum of the tags' forgery bounds, (words + 1)/p per message
        assert b.auth_forgery == pytest.approx(sum(bound(n) for n in lengths), rel=1e-12)
        # the short messages' 61-bit tags dominate; all nine over GF(2^61 - 1) would have been 1.3e-12 a block
        assert 1e-18 < b.auth_forgery < 1e-16


def test_the_pool_adds_the_blocks_net_bits_and_pays_the_tags_from_its_oldest_bits():
    _, blocks = first_blocks()
    initial = 5000
    pool = KeyPool(1, 2, 1, initial, iter(blocks))
    pool.advance(blocks[-1].time_s, step=7)
    assert pool.size == pool.added
    assert (pool.auth_tags, pool.auth_bits) == (27, sum(tag_bits(b) for b in blocks))
    assert pool.auth_forgery == pytest.approx(sum(b.auth_forgery for b in blocks))
    tags = [t for t in pool.ledger if t.purpose.startswith("tags of block")]
    assert sum(t.bits for t in tags) == pool.auth_bits and all(t.step == 7 for t in tags)
    assert pool.added == initial - HASH_KEY + sum(b.net_bits for b in blocks)
    # the hash key, then the three blocks' tags: the pre-shared pool's first bits, one after the other
    assert [(t.purpose, t.block, t.offset, t.bits) for t in pool.ledger] == \
        [("message hash key", 0, 0, HASH_KEY)] + \
        [(f"tags of block {k + 1}", 0, HASH_KEY + sum(tag_bits(b) for b in blocks[:k]), tag_bits(blocks[k]))
         for k in range(3)]


def test_the_pool_summary_gives_the_tags_and_the_net_bits_added():
    from qsdc_ros.otp.keyring import OtpLinkKeys

    _, blocks = first_blocks()
    keys = OtpLinkKeys([(1, 2), (2, 1)], 1, 20_000, lambda i, j: iter(blocks), 2, 0.01, 0.0)
    stream = keys.stream(1, 2)
    stream.draw(130)  # 1.31 s: the three blocks came in (one every 0.415 s)
    p = pool_summaries({1: keys})["1>2"]
    assert p["blocks"] == 3 and p["auth_tags"] == 27 and p["auth_bits"] == sum(tag_bits(b) for b in blocks)
    assert p["bits_added"] == 20_000 - HASH_KEY + sum(b.net_bits for b in blocks) and p["message_key_bits"] == HASH_KEY
    assert p["bits_taken"] == 61 + 131 * 63 and p["bits_left"] == p["bits_added"] - p["bits_taken"]


def test_steps_and_tags_take_the_pool_as_one_fifo_so_a_block_is_spent_only_after_those_before_it():
    _, blocks = first_blocks()
    pool = KeyPool(1, 2, 1, 20_000, iter(blocks))
    for step in range(250):
        pool.advance(step * 0.01, step)
        pool.take(63, step, "step")
    # every take begins where the one before it ended, block after block: no bit twice, none skipped
    position = (0, 0)
    for take in pool.ledger:
        if take.offset == 0 and take.block > position[0]:
            position = (take.block, 0)
        assert (take.block, take.offset) == position, (take, position)
        position = (take.block, take.offset + take.bits)
    # 250 steps of 63 bits and three blocks' tags stay within the pre-shared bits: no BB84 block is spent yet
    assert 250 * 63 + sum(tag_bits(b) for b in blocks) + HASH_KEY < 20_000 and {t.block for t in pool.ledger} == {0}


def test_a_pool_too_small_for_the_first_blocks_tags_aborts_it_and_stays_dry():
    _, blocks = first_blocks()
    first = tag_bits(blocks[0]) + HASH_KEY  # what the first block's authentication takes
    pool = KeyPool(1, 2, 1, first - 1, iter(blocks))
    pool.advance(blocks[-1].time_s)
    assert pool.size == pool.added == first - 1 and pool.auth_bits == 0  # nothing paid, nothing added
    assert len(pool.aborted) == 3
    assert pool.aborted[0].reason == (f"block 1 aborted: its 9 Wegman-Carter tags need {first} bits, the pool holds "
                                      f"{first - 1}: its messages cannot be authenticated")
    just = KeyPool(1, 2, 1, first, iter(blocks))  # exactly the tags and their hash key: the first block comes in
    just.advance(blocks[0].time_s)
    assert not just.aborted and just.size == blocks[0].bits


def test_steps_leave_the_next_blocks_tags_so_a_drained_pool_still_takes_its_blocks_in():
    _, blocks = first_blocks()
    pool = KeyPool(1, 2, 1, 2000, iter(blocks))
    first = tag_bits(blocks[0]) + HASH_KEY
    assert pool.reserve == blocks[0].auth_bits + HASH_KEY == first and pool.available == 2000 - first
    drained = 0
    for step in range(10_000):  # steps of 63 bits every 10 ms, far more than the pool gets
        pool.advance(step * 0.01, step)
        assert pool.size >= pool.reserve  # never below what the next block's tags take
        if pool.available >= 63:
            pool.take(63, step, "step")
        else:
            drained += 1
        if len(pool.refills) == len(blocks):
            break
    assert drained > 0 and not pool.aborted and len(pool.refills) == 3  # starved steps, yet every block came in
    assert pool.reserve == 0 and pool.available == pool.size  # no block left to come: nothing kept back


def test_an_aborted_block_pays_the_tags_of_the_messages_before_its_decision():
    _, blocks = first_blocks(intercept=0.9)
    assert all(b.aborted and b.auth_tags == 5 and b.auth_bits == tag_bits(b) for b in blocks)
    assert all(len(b.messages) == 5 and "QBER" in b.reason for b in blocks)
    pool = KeyPool(1, 2, 1, 3000, iter(blocks))
    pool.advance(blocks[-1].time_s)
    # 3000 bits pay the hash key and three aborted blocks' five tags; none of them adds a bit
    assert pool.size == pool.added == 3000 - HASH_KEY - sum(tag_bits(b) for b in blocks) and pool.auth_tags == 15


def test_a_block_whose_key_would_not_pay_its_tags_is_aborted(monkeypatch):
    from dataclasses import replace

    from qsdc_ros.otp import supply

    profile = load_profile("snspd-ull")
    model = profile.at(50.0)
    outcome = lambda: supply.block_outcome.__wrapped__(profile, model, int(profile.pulses(model)), 1, 1, 2, 1, 0.0)  # noqa: E731
    nine = tag_bits(outcome())  # what the real block's nine tags take
    real = supply.simulate_block

    def short(*args, **kwargs):  # the real block, its finite-key length cut to just its nine tags
        return replace(real(*args, **kwargs), final_bits=nine)

    monkeypatch.setattr(supply, "simulate_block", short)
    b = outcome()
    assert b.aborted and b.auth_tags == 5 and b.net_bits == -tag_bits(b)
    assert b.reason == f"block 1 aborted: its {nine}-bit key would not pay the {nine} bits of its 9 tags"
