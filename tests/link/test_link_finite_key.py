"""The finite-key bound of Lim, Curty, Walenta, Xu, Zbinden, PRA 89, 022307 (2014), against their Sec. IV."""

import itertools
import math

import pytest

from qsdc_ros.link.finite_key import (
    FiniteKeyParameters,
    expected_counts,
    finite_key_rate,
    gamma,
    key_length,
    lim_kappa_length,
    optimise,
    pulses_for_key_bits,
)
from qsdc_ros.link.keyrate import binary_entropy
from qsdc_ros.link.model import Intensities, LinkModel

#: Lim et al.'s system model: eta_Bob 10 %, p_dc 6e-7 per detector (two), e_mis 0.5 %, p_ap 4 %, f_EC 1.16, mu3 2e-4
LIM = LinkModel(bob_efficiency=0.10, dark_count=1.0 - (1.0 - 6e-7) ** 2, misalignment=5e-3, afterpulse=0.04,
                ec_efficiency=1.16, intensities=Intensities(0.5, 0.1, 2e-4))
GYS = LinkModel(attenuation_db_per_km=0.21, bob_efficiency=0.045, dark_count=1.7e-6, misalignment=0.033,
                ec_efficiency=1.22, clock_hz=2e6, intensities=Intensities(0.48, 0.1, 2e-4))


def lim_optimum(length_km: float, key_bits: float):
    """Their Fig. 1: the rate optimised over (q_X, p1, p2, mu1, mu2) at a fixed n_X, eps_sec = 1e-15 l,
    eps_cor = 1e-15."""
    model = LIM.at(length_km)
    return optimise(model, lambda p: lim_kappa_length(model, p, pulses_for_key_bits(model, p, key_bits)),
                    FiniteKeyParameters(eps_cor=1e-15)).result


def test_lim_small_blocks_reach_about_135_km():
    # published: "even if we use a block size of 10^4, keys can still be distributed over 135 km"; ours: ~131 km
    assert lim_optimum(125.0, 1e4).length > 0
    assert lim_optimum(140.0, 1e4).length == 0


def test_lim_large_blocks_gain_little_at_100_km():
    # published: at 100 km the rate with n_X = 1e9 is about 1.75 times the one with n_X = 1e7
    ratio = lim_optimum(100.0, 1e9).per_pulse / lim_optimum(100.0, 1e7).per_pulse
    assert ratio == pytest.approx(1.75, abs=0.1)


def test_finite_key_rate_grows_with_the_block_towards_the_asymptotic_rate():
    model, params = GYS.at(50.0), FiniteKeyParameters()
    rates = [finite_key_rate(model, params, n).result.per_pulse for n in (1e9, 1e10, 1e11, 1e13, 1e15)]
    limit = finite_key_rate(model, params, math.inf).result.per_pulse
    assert all(a < b for a, b in itertools.pairwise(rates)) and rates[-1] < limit
    assert rates[-1] == pytest.approx(limit, rel=0.01)


def test_asymptotic_bound_at_expected_counts_is_the_decoy_formula_with_near_vacuum_decoys():
    # with mu3 -> 0 and mu2 -> 0 the three-intensity bounds tend to the exact Y_1, e_1 and Y_0 of the channel
    model = GYS.at(30.0)
    params = FiniteKeyParameters(Intensities(0.48, 1e-4, 0.0), probabilities=(0.98, 0.01, 0.01), basis_x=0.9)
    got = key_length(expected_counts(model, params, math.inf), params.levels(model), params, 0.0)
    tau1 = sum(p * math.exp(-k) * k for k, p in zip(params.levels(model), params.probabilities, strict=True))
    q = params.basis_x ** 2
    assert got.s_x1 == pytest.approx(q * tau1 * model.yield_n(1), rel=1e-3)
    assert got.v_z1 / got.s_z1 == pytest.approx(model.error_n(1), rel=1e-2)


def test_block_time_and_block_size_in_key_bits():
    model, params = GYS.at(25.0), FiniteKeyParameters()
    rate = finite_key_rate(model, params, 4e10)
    assert rate.block_time_s == pytest.approx(2e4) and rate.per_second == pytest.approx(rate.result.per_pulse * 2e6)
    pulses = pulses_for_key_bits(model, params, 1e8)
    assert expected_counts(model, params, pulses).key_bits == pytest.approx(1e8)


def test_leakage_and_penalties_are_subtracted_once():
    model, params = GYS.at(25.0), FiniteKeyParameters()
    counts = expected_counts(model, params, 1e10)
    base = key_length(counts, params.levels(model), params, 0.0)
    leaky = key_length(counts, params.levels(model), params, 1e5)
    assert base.bits - leaky.bits == pytest.approx(1e5)
    penalty = 6 * math.log2(21 / params.eps_sec) + math.log2(2 / params.eps_cor)
    assert base.bits == pytest.approx(base.s_x0 + base.s_x1 * (1 - binary_entropy(base.phase_error)) - penalty)


def test_gamma_shrinks_with_the_samples():
    assert gamma(1e-9, 0.03, 1e6, 1e6) < gamma(1e-9, 0.03, 1e4, 1e4) < gamma(1e-12, 0.03, 1e4, 1e4)
    assert gamma(1e-9, 0.0, 1e4, 1e4) == math.inf
