"""Block-level simulation: drawn counts, Cascade leakage on sampled sub-blocks, and the finite-key length."""

import numpy as np
import pytest

from qsdc_ros.link.block import block_rng, draw_counts, simulate_block
from qsdc_ros.link.cascade_leak import CascadeLeakage, run_cascade
from qsdc_ros.link.finite_key import FiniteKeyParameters, expected_counts, finite_key_rate
from qsdc_ros.link.model import Intensities, LinkModel
from qsdc_ros.security.bb84 import VERIFY_BITS, Bb84Config
from qsdc_ros.security.key_exchange import exchange_link

GYS = LinkModel(attenuation_db_per_km=0.21, bob_efficiency=0.045, dark_count=1.7e-6, misalignment=0.033,
                ec_efficiency=1.22, clock_hz=2e6, intensities=Intensities(0.48, 0.1, 2e-4))
PARAMS = FiniteKeyParameters()
BLOCKS = 100


def test_mean_final_length_matches_the_bound_at_expected_counts():
    # tolerance 1 %: the bound is nonlinear in the counts, so its mean over blocks is not exactly the bound at the
    # mean counts (here ~0.1 % apart, with a block-to-block spread of ~1 %)
    model, pulses = GYS.at(25.0), 10 ** 10
    expected = finite_key_rate(model, PARAMS, pulses).result.length
    lengths = np.array([simulate_block(model, PARAMS, pulses, block_rng(7, 1, 2, b)).final_bits
                        for b in range(BLOCKS)])
    assert expected > 0 and lengths.mean() == pytest.approx(expected, rel=0.01)
    assert 0.002 < lengths.std() / expected < 0.05


def test_drawn_counts_have_the_expected_means():
    model, pulses = GYS.at(60.0), 10 ** 10
    mean = expected_counts(model, PARAMS, pulses)
    draws = [draw_counts(model, PARAMS, pulses, block_rng(3, 2, 1, b)) for b in range(BLOCKS)]
    for field in ("n_x", "m_x", "n_z", "m_z"):
        total = np.sum([getattr(c, field) for c in draws], axis=0)
        want = BLOCKS * np.asarray(getattr(mean, field))
        assert np.all(np.abs(total - want) < 4.0 * np.sqrt(want) + 1.0), field


def test_a_block_depends_on_its_seed_link_and_index_only():
    model = GYS.at(40.0)
    one = simulate_block(model, PARAMS, 10 ** 10, block_rng(1, 1, 2, 5))
    assert simulate_block(model, PARAMS, 10 ** 10, block_rng(1, 1, 2, 5)) == one
    assert simulate_block(model, PARAMS, 10 ** 10, block_rng(1, 2, 1, 5)).counts != one.counts
    assert one.block_time_s == pytest.approx(5e3) and one.bits_per_second == pytest.approx(one.final_bits / 5e3)


def test_cascade_leakage_of_sub_blocks_matches_a_whole_exchange():
    # the per-pulse exchange's Cascade (2^15 qubits, QBER 3.3 %) against the sub-block measurement at 3.3 %
    exchange = exchange_link((1, 2), Bb84Config(qubits=2 ** 15, channel_noise=0.066), 4, b"k" * 32)
    whole = (exchange.leaked_bits - VERIFY_BITS) / exchange.key_bits
    sampled = CascadeLeakage(seed=4).at(exchange.qber)
    assert sampled.residual_errors == 0 and 1.05 < sampled.efficiency < 1.4
    assert sampled.leak_per_bit == pytest.approx(whole, rel=0.1)


def test_block_with_cascade_leakage_and_its_cache():
    model = GYS.at(25.0)
    leakage = CascadeLeakage(seed=2)
    first = simulate_block(model, PARAMS, 10 ** 10, block_rng(2, 1, 2, 0), leakage)
    second = simulate_block(model, PARAMS, 10 ** 10, block_rng(2, 1, 2, 1), leakage)
    assert first.cascade is second.cascade  # one QBER bin: measured once
    assert first.finite.leaked_ec == pytest.approx(first.cascade.leak_per_bit * first.counts.key_bits)
    assert abs(first.cascade.qber - first.counts.qber_x) <= leakage.bin_width
    assert first.final_bits > 0


def test_cascade_corrects_a_sub_block():
    run = run_cascade(4096, 0.02, np.random.default_rng(0))
    assert run.errors > 0 and run.residual_errors == 0 and run.leaked_bits > run.errors
