"""The pool a key manager fills (key_source=etsi014): batches in order, each from its first step; the same bits as the
modelled pool when the KME serves that pool's bits."""

from __future__ import annotations

import pytest

from qsdc_ros.otp.delivered import Batch, DeliveredPool
from qsdc_ros.otp.layout import OtpLayout, copies_per_step
from qsdc_ros.otp.pool import KeyPool, PoolEmpty
from qsdc_ros.otp.stream import OtpStream

LAYOUT = OtpLayout(0.0, copies_per_step(0))
DT = 0.01


def keys_of(pool: KeyPool, bits: int, count: int) -> tuple[tuple[str, bytes], ...]:
    """``count`` keys of ``bits`` bits taken from ``pool`` as a KME serving it gives them."""
    return tuple((f"k{n}", pool.take(bits, -1, "kme").to_bytes(bits // 8, "little")) for n in range(count))


def test_a_stream_over_delivered_keys_draws_what_the_modelled_pool_draws():
    model = KeyPool(1, 2, seed=7, initial_bits=256 * 40)
    served = KeyPool(1, 2, seed=7, initial_bits=256 * 40)  # the KME's copy of the same pool
    delivered = DeliveredPool(1, 2, DT)
    delivered.deliver(Batch(0, -1, keys_of(served, 256, 10)))
    delivered.deliver(Batch(1, 30, keys_of(served, 256, 30)))
    a, b = OtpStream(model, LAYOUT, DT), OtpStream(delivered, LAYOUT, DT)
    steps = (256 * 40 - 61) // LAYOUT.bits
    for step in range(steps + 5):
        assert a.draw(step) == b.draw(step), step
        assert a.pad(step) == b.pad(step), step
    assert a.starved == b.starved == list(range(steps, steps + 5))


def test_a_batch_is_taken_in_at_its_first_step_and_not_before():
    served = KeyPool(1, 2, seed=3, initial_bits=10 ** 5)
    pool = DeliveredPool(1, 2, DT)
    pool.deliver(Batch(0, -1, keys_of(served, 256, 1)))
    pool.deliver(Batch(1, 5, keys_of(served, 256, 2)))
    assert pool.size == 256 and pool.ahead == 768
    pool.advance(0.0, 4)
    assert pool.size == 256
    pool.advance(0.0, 5)
    assert pool.size == 768 and [r.block for r in pool.refills] == [1, 2, 3]
    with pytest.raises(PoolEmpty):
        pool.take(769, 5, "step")


def test_batches_come_in_order_or_are_refused():
    pool = DeliveredPool(1, 2, DT)
    pool.deliver(Batch(1, -1, (("k1", b"\0" * 32),)))  # batch 0 refused at an end: delivered at neither
    with pytest.raises(ValueError, match="batch 1 delivered after batch 1"):
        pool.deliver(Batch(1, 5, (("k2", b"\0" * 32),)))


@pytest.mark.parametrize("held, waiting, expected", [
    (61 + 10 * 63, [], 10),  # pays steps 0-9, dry at 10
    (61 + 10 * 63, [(20, 63 * 8)], 10),  # the next batch comes in too late for step 10
    (61 + 10 * 63, [(10, 63 * 8)], 18),  # ... or just in time: 8 more steps
    (30, [], 0),  # not even the hash key
])
def test_the_dry_step_counts_the_held_bits_and_the_batches_from_their_first_steps(held, waiting, expected):
    pool = DeliveredPool(1, 2, DT)
    pool.deliver(Batch(0, -1, (("k0", bytes((held + 7) // 8)),)))
    pool.take(8 * ((held + 7) // 8) - held, -1, "unused")  # the pool now holds exactly ``held`` bits
    for n, (first, bits) in enumerate(waiting, start=1):
        pool.deliver(Batch(n, first, ((f"k{n}", bytes(bits // 8)),)))
    assert pool.size == held
    assert pool.dry_step(0, 63, 61) == expected
