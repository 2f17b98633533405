"""The project's per-pulse BB84 (density matrices, sifting, Cascade, Toeplitz) driven through a lossy, noisy link.

The per-pulse exchange of :mod:`qsdc_ros.security.bb84` measures every qubit it is
sent. On a lossy link Bob measures only what he detects, and detection does not
depend on Alice's bit or basis, so an exchange on a lossy link is the exchange of the
detected pulses alone. This adapter therefore works in two stages:

1. every pulse (weak coherent, intensity mu): a Poisson photon number n, a photon
   detection with probability 1 - (1 - eta)^n and, independently, a dark count with
   probability Y0 (arrays over the pulses: the per-pulse path);
2. the detected pulses are the qubits of a :func:`~qsdc_ros.security.key_exchange.exchange_link`
   whose quantum channel (:class:`LossyChannel`) hands Bob, for each, what he measures:
   Alice's state depolarized with probability 2 e_det when a photon was detected (an
   error e_det in either basis), the maximally mixed state on a dark count alone.

No decoys (one intensity) and no afterpulses: this validates the block-level
detections and errors (:mod:`qsdc_ros.link.block`) against density matrices and
measurements, at one intensity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..quantum.channel import depolarizing_batch
from ..security.bb84 import Bb84Config, Bb84Result
from ..security.bb84_messages import QubitBatch
from ..security.key_exchange import exchange_link
from .model import LinkModel

#: tag of the per-pulse detection stream
PULSE_STREAM = 0x9E25


@dataclass(frozen=True)
class PulseDetections:
    """Which of ``pulses`` pulses Bob detected.

    Attributes
    ----------
    pulses : int
        Pulses sent.
    photon : numpy.ndarray
        (detections,) booleans, in pulse order: True when a photon was detected, False for a dark count alone.
    """

    pulses: int
    photon: np.ndarray

    @property
    def detections(self) -> int:
        """Pulses Bob detected."""
        return len(self.photon)


def draw_detections(model: LinkModel, pulses: int, mu: float, rng: np.random.Generator) -> PulseDetections:
    """Photon numbers, photon detections and dark counts of ``pulses`` pulses of intensity ``mu`` (photons per pulse).

    Afterpulses are not modelled here; a model with afterpulses is refused.
    """
    if model.afterpulse:
        raise ValueError("the per-pulse path does not model afterpulses; use a model with afterpulse = 0")
    photons = rng.poisson(mu, pulses)
    if model.transmittance < 1.0:
        photon = rng.random(pulses) < -np.expm1(photons * np.log1p(-model.transmittance))  # 1 - (1 - eta)^n
    else:
        photon = photons > 0
    dark = rng.random(pulses) < model.dark_count
    return PulseDetections(pulses, photon[photon | dark])


class LossyChannel:
    """The quantum channel of the detected qubits: ``channel(QubitBatch) -> QubitBatch`` as Bob will measure it.

    Parameters
    ----------
    model : LinkModel
        Its misalignment e_det.
    detections : PulseDetections
        Qubit i of the exchange is the i-th detected pulse.
    """

    def __init__(self, model: LinkModel, detections: PulseDetections):
        self.noise = 2.0 * model.misalignment
        self.photon = detections.photon

    def __call__(self, batch: QubitBatch) -> QubitBatch:
        states = depolarizing_batch(np.asarray(batch.states), self.noise).copy()
        dark_only = ~self.photon[batch.start:batch.start + len(states)]
        states[dark_only] = 0.5 * np.eye(2)
        return QubitBatch(batch.link, batch.start, states)


@dataclass(frozen=True)
class PerPulseResult:
    """A per-pulse exchange on a lossy link: the detections, the BB84 outcome of the detected qubits, and the
    classical messages the exchange sent (sender, kind, bytes its tag covers; in order, both directions)."""

    detections: PulseDetections
    result: Bb84Result
    messages: tuple[tuple[str, str, int], ...] = ()


def lossy_exchange(model: LinkModel, pulses: int, seed: int, mu: float | None = None,
                   link: tuple[int, int] = (1, 2), auth_key: bytes = b"qsdc per-pulse link key".ljust(32, b".")
                   ) -> PerPulseResult:
    """Send ``pulses`` pulses of intensity ``mu`` (the model's signal when omitted; photons per pulse) on ``link``
    and run the project's BB84 on the detected ones.

    The detections come from default_rng([seed, PULSE_STREAM, i, j]); the exchange's own generators
    from ``seed`` as in :class:`~qsdc_ros.security.bb84.Bb84Alice` and ``Bb84Bob``.
    """
    mu = model.intensities.signal if mu is None else float(mu)
    detections = draw_detections(model, pulses, mu, np.random.default_rng([seed, PULSE_STREAM, *link]))
    if detections.detections == 0:
        return PerPulseResult(detections, Bb84Result((link[0], link[1]), "aborted", "no detections"))
    config = Bb84Config(qubits=detections.detections, channel_noise=0.0)
    transcript: list = []
    result = exchange_link(link, config, seed, auth_key, LossyChannel(model, detections), transcript)
    return PerPulseResult(detections, result, tuple(transcript))
