"""The link model and the asymptotic decoy-state key rate, against Ma, Qi, Zhao, Lo, PRA 72, 012326 (2005)."""

from dataclasses import replace

import pytest
from scipy.stats import poisson

from qsdc_ros.link.keyrate import (
    asymptotic_max_distance,
    asymptotic_rate,
    exact_single_photon,
    optimal_signal,
    vacuum_weak_bounds,
)
from qsdc_ros.link.model import FIBER_DELAY_S_PER_KM, IDEAL, Intensities, LinkModel

#: the GYS row of Ma et al.'s Table 1 with f(e) = 1.22 (their text)
GYS = LinkModel(attenuation_db_per_km=0.21, bob_efficiency=0.045, dark_count=1.7e-6, misalignment=0.033,
                ec_efficiency=1.22, clock_hz=2e6, intensities=Intensities(0.48, 0.1, 0.0), name="gys")


def test_acceptance_gys_maximum_distance_and_optimal_signal():
    # published: ~142 km with infinite decoys (issue 19, Lo-Ma-Chen Fig. / Ma et al.), mu_opt ~ 0.48 for f = 1.22
    assert asymptotic_max_distance(GYS) == pytest.approx(142.0, rel=0.01)
    for length in (10.0, 50.0, 100.0):
        assert optimal_signal(GYS.at(length)).mu == pytest.approx(0.48, abs=0.01)
    # f applied to the error-correction term only: with f = 1 the optimum moves up (Ma et al.: ~0.54)
    assert optimal_signal(replace(GYS, ec_efficiency=1.0).at(50.0)).mu == \
        pytest.approx(0.54, abs=0.01)


def test_sifting_factor_scales_the_rate_but_not_the_distance():
    half, full = asymptotic_rate(GYS.at(50.0), sifting=0.5), asymptotic_rate(GYS.at(50.0), sifting=1.0)
    assert full.per_pulse == pytest.approx(2.0 * half.per_pulse, rel=1e-12)
    assert half.per_second == pytest.approx(half.per_pulse * 2e6)
    assert asymptotic_rate(GYS.at(143.0)).per_pulse == 0.0 < asymptotic_rate(GYS.at(141.0)).per_pulse


def test_vacuum_weak_bounds_bound_the_channel_and_approach_infinite_decoys():
    for length in (0.0, 60.0, 120.0):
        model = GYS.at(length)
        exact, bound = exact_single_photon(model, 0.48), vacuum_weak_bounds(model, 0.48, 0.05)
        assert bound.yield_1 <= exact.yield_1 and bound.error_1 >= exact.error_1
    infinite = asymptotic_max_distance(GYS)
    weak = [asymptotic_max_distance(GYS, "vacuum+weak", nu=nu) for nu in (0.2, 0.05, 0.01)]
    assert weak[0] < weak[1] < weak[2] < infinite and weak[2] == pytest.approx(infinite, rel=0.005)


def test_gain_and_qber_are_the_photon_number_averages_of_the_yields():
    model = LinkModel(length_km=80.0, detector_efficiency=0.2, dark_count=1e-5, misalignment=0.02)
    mu = 0.6
    weights = poisson.pmf(range(40), mu)
    gain = sum(w * model.yield_n(n) for n, w in enumerate(weights))
    wrong = sum(w * model.yield_n(n) * model.error_n(n) for n, w in enumerate(weights))
    assert model.gain(mu) == pytest.approx(gain, rel=1e-12)
    assert model.qber(mu) == pytest.approx(wrong / gain, rel=1e-12)


def test_transmittance_delay_and_the_ideal_default():
    assert GYS.at(50.0).transmittance == pytest.approx(0.045 * 10 ** (-1.05), rel=1e-12)
    assert LinkModel(detector_efficiency=0.5, length_km=10.0).transmittance == pytest.approx(0.5 * 10 ** -0.2)
    assert pytest.approx(4.9e-6, rel=0.01) == FIBER_DELAY_S_PER_KM  # c / n, n ~ 1.47: ~5 us/km
    assert LinkModel(length_km=100.0).delay_s == pytest.approx(4.9e-4, rel=0.01)
    assert IDEAL.ideal and IDEAL.transmittance == 1.0 and IDEAL.qber(0.5) == 0.0
    assert asymptotic_max_distance(IDEAL) == 2000.0  # no noise: no cut-off within the search range


@pytest.mark.parametrize("bad", [dict(misalignment=0.6), dict(dark_count=-1e-6), dict(ec_efficiency=0.9),
                                 dict(length_km=-1.0)])
def test_unphysical_models_are_refused(bad):
    with pytest.raises(ValueError):
        LinkModel(**bad)
    with pytest.raises(ValueError):
        Intensities(0.1, 0.1, 0.0)
