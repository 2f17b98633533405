"""Block-level simulation of one decoy-state BB84 block: counts drawn from their distributions, no loop over pulses.

For a block of N pulses on a link: Alice's choices of intensity k and basis, and Bob's
basis, split N multinomially into cells (k, X, X), (k, Z, Z) and the discarded
mismatched bases; the detections of a cell are Binomial(cell, Q_k) and their errors
Binomial(detections, E_k) (:class:`~qsdc_ros.link.model.LinkModel`: pulses are
independent, and so is each detection's error given the intensity). This is the
exact distribution of the counts the finite-key bound takes, for the cost of a dozen
draws however large N is. Error correction discloses what the project's Cascade
discloses at the block's observed X-basis QBER (:mod:`qsdc_ros.link.cascade_leak`),
or f_EC n_X h(E_X) when no Cascade is given; the final length is the bound of
:func:`~qsdc_ros.link.finite_key.key_length` at the drawn counts.

Randomness: one :func:`block_rng` per (seed, link, block), so that a block's outcome
does not depend on which other blocks or links were simulated, nor in which order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cascade_leak import CascadeLeakage, CascadeMeasurement
from .finite_key import Counts, FiniteKeyParameters, FiniteKeyResult, key_length, shannon_leakage
from .model import LinkModel

#: tag of the block streams
BLOCK_STREAM = 0xB10C


def block_rng(seed: int, source: int, destination: int, block: int) -> np.random.Generator:
    """The random stream of block ``block`` of link ``source``>``destination`` in a run with ``seed``."""
    return np.random.default_rng([seed, BLOCK_STREAM, source, destination, block])


def cell_probabilities(params: FiniteKeyParameters) -> np.ndarray:
    """P(intensity k, both in X) for k = 1..3, then P(k, both in Z), then P(bases differ): 7 numbers summing to 1."""
    p = np.asarray(params.probabilities, dtype=float)
    qx = params.basis_x
    matched = np.concatenate([p * qx * qx, p * (1.0 - qx) ** 2])
    return np.append(matched, max(0.0, 1.0 - matched.sum()))


def draw_counts(model: LinkModel, params: FiniteKeyParameters, pulses: int, rng: np.random.Generator) -> Counts:
    """Detections and errors per intensity and basis of a block of ``pulses`` pulses (whole numbers)."""
    levels = params.levels(model)
    cells = rng.multinomial(int(pulses), cell_probabilities(params))[:6]
    gains = np.array([model.gain(k) for k in levels] * 2)
    qbers = np.array([model.qber(k) for k in levels] * 2)
    detected = rng.binomial(cells, np.minimum(gains, 1.0))
    wrong = rng.binomial(detected, qbers)

    def as_tuple(a):
        return tuple(int(v) for v in a)

    return Counts(int(pulses), as_tuple(detected[:3]), as_tuple(wrong[:3]), as_tuple(detected[3:]),
                  as_tuple(wrong[3:]))


@dataclass(frozen=True)
class BlockResult:
    """One simulated block.

    Attributes
    ----------
    finite : FiniteKeyResult
        The bound at the drawn counts (``finite.counts``) with the leakage below.
    cascade : CascadeMeasurement or None
        The Cascade sub-blocks the leakage was scaled from (None: f_EC n_X h(E_X)).
    final_bits : int
        Secret bits the block yields.
    block_time_s : float
        Time the source takes to send the block (s).
    """

    finite: FiniteKeyResult
    cascade: CascadeMeasurement | None
    final_bits: int
    block_time_s: float

    @property
    def counts(self) -> Counts:
        """The drawn detections and errors."""
        return self.finite.counts

    @property
    def bits_per_second(self) -> float:
        """Secret bits per second of source time (bit/s)."""
        return self.final_bits / self.block_time_s


def intercepted(counts: Counts, fraction: float, rng: np.random.Generator) -> Counts:
    """``counts`` after an intercept-resend eavesdropper measured a share ``fraction`` of the pulses in a random
    basis and resent what she saw: each sifted bit flips with probability ``fraction`` / 4 (her basis is wrong
    half the time, and then the bit is wrong half the time). Her effect on the yields is neglected."""
    flip = 0.25 * fraction

    def flipped(detected, wrong):
        d, w = np.asarray(detected), np.asarray(wrong)
        out = w - rng.binomial(w, flip) + rng.binomial(d - w, flip)
        return tuple(int(v) for v in out)

    return Counts(counts.pulses, counts.n_x, flipped(counts.n_x, counts.m_x), counts.n_z,
                  flipped(counts.n_z, counts.m_z))


def simulate_block(model: LinkModel, params: FiniteKeyParameters, pulses: int, rng: np.random.Generator,
                   cascade: CascadeLeakage | None = None, intercept: float = 0.0) -> BlockResult:
    """Simulate one block of ``pulses`` pulses on ``model``.

    Parameters
    ----------
    model : LinkModel
    params : FiniteKeyParameters
    pulses : int
        N, pulses sent in the block.
    rng : numpy.random.Generator
        The block's stream (:func:`block_rng`).
    cascade : CascadeLeakage, optional
        Leakage measured with the project's Cascade; f_EC n_X h(E_X) of the model when omitted.
    intercept : float
        Share of the pulses an intercept-resend eavesdropper takes (:func:`intercepted`); 0 draws nothing more.

    Returns
    -------
    BlockResult
    """
    counts = draw_counts(model, params, pulses, rng)
    if intercept:
        counts = intercepted(counts, intercept, rng)
    measured = None
    if cascade is None or counts.key_bits == 0:
        leaked = shannon_leakage(counts, model.ec_efficiency)
    else:
        measured = cascade.at(counts.qber_x)
        leaked = measured.leak_per_bit * counts.key_bits
    finite = key_length(counts, params.levels(model), params, leaked)
    return BlockResult(finite, measured, finite.length, pulses / model.clock_hz)
