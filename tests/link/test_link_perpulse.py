"""The per-pulse BB84 path (density matrices, sifting, Cascade, Toeplitz) on a lossy link vs the block-level draws."""

import math

import numpy as np
import pytest

from qsdc_ros.link.block import block_rng, draw_counts
from qsdc_ros.link.finite_key import FiniteKeyParameters
from qsdc_ros.link.model import Intensities, LinkModel
from qsdc_ros.link.perpulse import LossyChannel, PulseDetections, draw_detections, lossy_exchange
from qsdc_ros.security.bb84_messages import QubitBatch

#: a lossy link whose QBER (6.4 %) is half dark counts, half misalignment: Q = 5.5e-3, ~33 000 detections per 6e6 pulses
NOISY = LinkModel(bob_efficiency=1e-2, dark_count=5e-4, misalignment=0.02, intensities=Intensities(0.5, 0.1, 0.0))
PULSES = 6_000_000


def sigma(q: float, n: int) -> float:
    return math.sqrt(q * (1.0 - q) / n)


def test_per_pulse_qber_agrees_with_the_block_level_one():
    per_pulse = lossy_exchange(NOISY, PULSES, seed=3)
    r = per_pulse.result
    # the block-level draws of the same block size, signal intensity only, standard BB84 bases
    signal_only = FiniteKeyParameters(probabilities=(1.0, 0.0, 0.0), basis_x=0.5)
    counts = draw_counts(NOISY, signal_only, PULSES, block_rng(3, 1, 2, 0))
    sifted = counts.n_x[0] + counts.n_z[0]
    block_qber = (counts.m_x[0] + counts.m_z[0]) / sifted
    expected = NOISY.qber(0.5)
    assert abs(r.qber - block_qber) < 4.0 * math.hypot(sigma(expected, r.sample_bits), sigma(expected, sifted))
    assert abs(r.qber - expected) < 4.0 * sigma(expected, r.sample_bits)
    # detections and sifting: per pulse Q and Q / 2
    gain = NOISY.gain(0.5)
    assert abs(per_pulse.detections.detections - PULSES * gain) < 4.0 * math.sqrt(PULSES * gain)
    assert abs(r.sifted_bits - sifted) < 4.0 * math.sqrt(2.0 * PULSES * gain / 2.0)
    assert r.status == "ok" and r.final_bits > 0


def test_dark_count_share_of_the_detections():
    detections = draw_detections(NOISY, 2_000_000, 0.5, np.random.default_rng(1))
    photon = -math.expm1(-NOISY.transmittance * 0.5)
    dark_only = (1.0 - photon) * NOISY.dark_count
    share = dark_only / (photon + dark_only)
    n = detections.detections
    assert abs((~detections.photon).mean() - share) < 4.0 * sigma(share, n)


def test_lossy_channel_hands_bob_misaligned_photons_and_mixed_dark_counts():
    plus = np.array([[0.5, 0.5], [0.5, 0.5]], dtype=complex)
    batch = QubitBatch((1, 2), 2, np.stack([plus] * 3))
    channel = LossyChannel(NOISY, PulseDetections(10, np.array([True, True, True, False, True])))
    out = channel(batch).states
    assert out[0, 1, 0].real == pytest.approx(0.5 * (1.0 - 2 * 0.02))  # depolarized with 2 e_det: error e_det
    assert np.allclose(out[1], 0.5 * np.eye(2)) and np.allclose(out[2], out[0])
    assert np.array_equal(batch.states[0], plus)  # the sender's states are not changed


def test_afterpulses_are_refused_and_no_detection_aborts():
    with pytest.raises(ValueError, match="afterpulse"):
        draw_detections(LinkModel(afterpulse=0.01), 10, 0.5, np.random.default_rng(0))
    dark = lossy_exchange(LinkModel(bob_efficiency=0.0), 1000, seed=0)
    assert dark.detections.detections == 0 and dark.result.status == "aborted"
