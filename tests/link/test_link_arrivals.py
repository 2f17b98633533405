"""The QSDC data copies on a lossy link: today's channel at transmittance 1, silence at 1e-6, and exact vs shots."""

import numpy as np
import pytest

from qsdc_ros.control.links import IncomingLink, received_pair
from qsdc_ros.control.signals import TwinPair, identical_twins
from qsdc_ros.link.arrivals import (
    arrival_patterns,
    arrival_rng,
    copy_arrival,
    expected_copy,
    pattern_counts,
    sample_pair,
)
from qsdc_ros.link.model import IDEAL, LinkModel
from qsdc_ros.quantum.register import LocalRegister
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.quantum.validation import validate_density_matrix

from helpers import random_qubit


def test_transmittance_one_is_todays_channel_bit_for_bit(rng):
    ideal = copy_arrival(IDEAL)
    assert ideal.certain and ideal.photon_fraction == 1.0
    arrivals = sample_pair(ideal, 5, None)  # nothing drawn: no generator needed
    assert arrivals.first.all() and arrivals.second.all() and not arrivals.silent
    for p in (0.0, 0.03, 0.2):
        arrival = copy_arrival(LinkModel(misalignment=p / 2))  # e_det = p/2 is today's depolarizing p
        today = IncomingLink(1, 2, 0, channel_noise=p)
        for mixed in (False, True):
            twins = identical_twins(random_qubit(rng, mixed))
            split = TwinPair(random_qubit(rng, mixed), random_qubit(rng, mixed))
            for pair in (twins, split):
                mine, theirs = received_pair(pair, arrival), today.through_channel(pair)
                assert np.array_equal(mine.first, theirs.first) and np.array_equal(mine.second, theirs.second)
                assert (mine.second is mine.first) == (theirs.second is theirs.first)
    pair = identical_twins(random_qubit(rng, True))
    assert received_pair(pair, ideal).first is pair.first  # p = 0: the very array, as today


def test_transmittance_1e_minus_6_almost_never_arrives_and_never_fails(rng):
    far = LinkModel(length_km=300.0, attenuation_db_per_km=0.2)
    assert far.transmittance == pytest.approx(1e-6)
    arrival = copy_arrival(far)
    own = qubit_state(1.0, 0.3)
    copy = qubit_state(0.7, -0.4)
    heralds, silent = 0, 0
    for step in range(200):
        got = sample_pair(arrival, 500, arrival_rng(1, 2, 3, step))
        heralds += int(got.first.sum() + got.second.sum())
        silent += got.silent
        copies = [arrival.state(copy)] * int(got.first.any())
        out = LocalRegister(own, copies).evolve(0.2, 0.01)  # a step with no copy: the neighbour is silent
        validate_density_matrix(out)
    assert heralds <= 5 and silent >= 195  # 2e5 copies at 1e-6: 0.2 expected
    noisy = copy_arrival(LinkModel(length_km=300.0, attenuation_db_per_km=0.2, dark_count=1e-5))
    assert noisy.photon_fraction < 0.1  # heralds are mostly dark counts: a nearly mixed copy
    validate_density_matrix(noisy.state(copy))
    assert np.allclose(noisy.state(copy), 0.5 * np.eye(2), atol=0.05)


LINKS = [LinkModel(length_km=20.0, detector_efficiency=0.8, misalignment=0.01),
         LinkModel(length_km=60.0, dark_count=0.05, misalignment=0.03),
         LinkModel(length_km=5.0, detector_efficiency=0.5)]


def test_exact_expectation_equals_the_mean_over_sampled_arrivals(rng):
    own = qubit_state(1.1, 0.4)
    sent = [random_qubit(rng, False) for _ in LINKS]
    arrivals = [copy_arrival(model) for model in LINKS]
    held = [a.state(s) for a, s in zip(arrivals, sent, strict=True)]
    rotation, dt = 0.3, 0.05
    copies = [expected_copy(own, s, a) for s, a in zip(sent, arrivals, strict=True)]
    exact = LocalRegister(own, copies).evolve(rotation, dt)
    # the same expectation from the 2^3 patterns (linearity of the first-order step)
    probabilities = [a.probability for a in arrivals]
    mixture = sum(w * LocalRegister(own, [h for h, got in zip(held, pattern, strict=True) if got]).evolve(rotation, dt)
                  for pattern, w in arrival_patterns(probabilities))
    assert np.allclose(mixture, exact, atol=1e-14)
    # sampled: each repetition its own arrivals, each pattern evolved once; then sampled sigma_x outcomes
    shots = 40_000
    masks = np.column_stack([sample_pair(a, shots, arrival_rng(9, j, 0, 17)).first for j, a in enumerate(arrivals)])
    outs = {pattern: LocalRegister(own, [h for h, got in zip(held, pattern, strict=True) if got]).evolve(rotation, dt)
            for pattern in pattern_counts(masks)}
    counts = pattern_counts(masks)
    mean = sum(n * outs[pattern] for pattern, n in counts.items()) / shots
    spread = np.sqrt(sum(n * np.abs(outs[pattern] - exact) ** 2 for pattern, n in counts.items()) / shots)
    assert np.all(np.abs(mean - exact) <= 4.0 * spread / np.sqrt(shots) + 1e-15)
    measure = np.random.default_rng(5)
    ups = sum(measure.binomial(n, 0.5 * (1.0 + 2.0 * outs[pattern][1, 0].real)) for pattern, n in counts.items())
    x_exact = 2.0 * exact[1, 0].real
    assert abs((2.0 * ups - shots) / shots - x_exact) < 4.0 * np.sqrt((1.0 - x_exact ** 2) / shots)


def test_arrival_probability_and_the_state_given_a_herald():
    model = LinkModel(length_km=40.0, detector_efficiency=0.6, dark_count=1e-3, misalignment=0.02)
    arrival = copy_arrival(model)
    eta = model.transmittance
    assert arrival.probability == pytest.approx(eta + (1.0 - eta) * 1e-3)
    plus = qubit_state(np.pi / 2, 0.0)
    error = 0.5 - arrival.state(plus)[1, 0].real  # P(-) of |+> given a herald
    assert error == pytest.approx(model.error_n(1), rel=1e-12)  # the single-photon error rate of the key model
    stack = np.stack([plus, qubit_state(0.3, 1.0)])
    assert np.allclose(arrival.states(stack)[1], arrival.state(stack[1]))


def test_arrival_streams_are_per_link_and_step():
    arrival = copy_arrival(LinkModel(length_km=50.0))
    a = sample_pair(arrival, 64, arrival_rng(1, 2, 3, 4))
    assert np.array_equal(a.first, sample_pair(arrival, 64, arrival_rng(1, 2, 3, 4)).first)
    assert not np.array_equal(a.first, sample_pair(arrival, 64, arrival_rng(1, 2, 3, 5)).first)
    with pytest.raises(ValueError):
        sample_pair(arrival, 0, arrival_rng(1, 2, 3, 4))
    assert sum(w for _, w in arrival_patterns([0.3, 0.9, 0.5])) == pytest.approx(1.0)
