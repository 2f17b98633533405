"""One directed quantum link as physics: fiber, receiver, source, and what a pulse of intensity mu does on it.

Transmittance: eta = eta_Bob * 10^(-(alpha L + loss_extra) / 10), where eta_Bob is the
receiver's lumped efficiency (optics times detector; a profile may give it as one
number, as Ma, Qi, Zhao, Lo PRA 72, 012326 (2005) do, or as ``detector_efficiency``
alone). Propagation delay: L times ~4.9 us/km (c / n, n = 1.468).

Detection of a phase-randomized weak coherent pulse of mean photon number mu
(Poisson photon number): each photon is detected independently with probability
eta; a dark count (probability Y0 per detection window, both detectors together)
fires independently of the photons. So the yield of an n-photon pulse and its
error rate are

    Y_n = 1 - (1 - Y0)(1 - eta)^n,
    e_n Y_n = e_det (1 - (1 - eta)^n) + Y0 (1 - eta)^n / 2,

(a detected photon gives the wrong bit with the misalignment probability e_det; a
dark count without a photon gives a random bit), and averaged over the Poisson
distribution, the gain and the quantum bit error rate of intensity mu:

    Q_mu = 1 - (1 - Y0) exp(-eta mu),
    E_mu Q_mu = e_det (1 - exp(-eta mu)) + Y0 exp(-eta mu) / 2.

These are Ma et al.'s Eqs. (7)-(11) except that their additive forms
(Q_mu = Y0 + 1 - exp(-eta mu)) count a photon and a dark count in the same window
twice; the difference is of order Y0 eta, below 1e-12 per pulse for their GYS
setting. Afterpulses (probability p_ap per detection, Lim et al. PRA 89, 022307
(2014), Sec. IV) add p_ap Q_mu detections with random bits. Double clicks are
given a random bit (squashing) and so are part of these rates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

#: one-way propagation delay in fiber (s/km): n / c with n = 1.468 (standard single-mode fiber at 1550 nm)
FIBER_DELAY_S_PER_KM = 1.468 / 299792.458


@dataclass(frozen=True)
class Intensities:
    """Mean photon numbers per pulse of the signal and the two decoys (dimensionless), mu1 > mu2 + mu3,
    mu2 > mu3 >= 0."""

    signal: float = 0.5
    decoy: float = 0.1
    vacuum: float = 0.0

    def __post_init__(self):
        if not (self.signal > self.decoy + self.vacuum and self.decoy > self.vacuum >= 0.0):
            raise ValueError(f"intensities must satisfy signal > decoy + vacuum, decoy > vacuum >= 0; got "
                             f"{self.signal}, {self.decoy}, {self.vacuum}")

    def as_tuple(self) -> tuple[float, float, float]:
        """(signal, decoy, vacuum) photons per pulse."""
        return self.signal, self.decoy, self.vacuum


@dataclass(frozen=True)
class LinkModel:
    """A directed quantum link. The defaults are the ideal channel of today's runs: every photon arrives, no noise.

    Attributes
    ----------
    length_km : float
        Fiber length L (km).
    attenuation_db_per_km : float
        Fiber attenuation alpha (dB/km); 0.2 for standard fiber at 1550 nm.
    detector_efficiency : float
        Detection efficiency eta_det (dimensionless); with ``bob_efficiency`` None this is the receiver's efficiency.
    bob_efficiency : float or None
        Lumped receiver efficiency eta_Bob (optics times detector, dimensionless), replacing ``detector_efficiency``
        when a profile gives it as one number.
    extra_loss_db : float
        Fixed loss on top of the fiber's (dB): connectors, a lab attenuator emulating a channel.
    dark_count : float
        Dark-count (background) probability Y0 per detection window, both detectors together (dimensionless).
    misalignment : float
        Optical error e_det: probability that a detected photon gives the wrong bit (dimensionless).
    afterpulse : float
        Afterpulse probability p_ap per detection (dimensionless).
    clock_hz : float
        Source clock (pulses/s).
    intensities : Intensities
        Signal and decoy mean photon numbers (photons per pulse).
    ec_efficiency : float
        Error-correction efficiency f_EC >= 1: leaked bits per corrected bit over the Shannon limit h(E).
    name : str
        Profile name, for reports.
    """

    length_km: float = 0.0
    attenuation_db_per_km: float = 0.2
    detector_efficiency: float = 1.0
    bob_efficiency: float | None = None
    extra_loss_db: float = 0.0
    dark_count: float = 0.0
    misalignment: float = 0.0
    afterpulse: float = 0.0
    clock_hz: float = 1e9
    intensities: Intensities = field(default_factory=Intensities)
    ec_efficiency: float = 1.16
    name: str = "ideal"

    def __post_init__(self):
        for label, value in (("length_km", self.length_km), ("attenuation_db_per_km", self.attenuation_db_per_km),
                             ("extra_loss_db", self.extra_loss_db), ("clock_hz", self.clock_hz)):
            if not value >= 0.0:
                raise ValueError(f"{label} must be >= 0, got {value}")
        for label, value in (("detector_efficiency", self.detector_efficiency), ("dark_count", self.dark_count),
                             ("misalignment", self.misalignment), ("afterpulse", self.afterpulse),
                             ("bob_efficiency", 1.0 if self.bob_efficiency is None else self.bob_efficiency)):
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{label} must lie in [0, 1], got {value}")
        if self.misalignment > 0.5:
            raise ValueError(f"misalignment above 1/2 is a relabelled bit, got {self.misalignment}")
        if self.ec_efficiency < 1.0:
            raise ValueError(f"ec_efficiency is at least 1 (the Shannon limit), got {self.ec_efficiency}")

    # --- the link ------------------------------------------------------------
    def at(self, length_km: float) -> LinkModel:
        """The same hardware over ``length_km`` (km) of fiber."""
        return replace(self, length_km=float(length_km))

    @property
    def receiver_efficiency(self) -> float:
        """eta_Bob (dimensionless): the lumped figure when given, else the detector efficiency."""
        return self.detector_efficiency if self.bob_efficiency is None else self.bob_efficiency

    @property
    def loss_db(self) -> float:
        """Channel loss alpha L + extra (dB), the receiver excluded."""
        return self.attenuation_db_per_km * self.length_km + self.extra_loss_db

    @property
    def channel_transmittance(self) -> float:
        """10^(-loss / 10) (dimensionless): the probability that a photon reaches the receiver."""
        return 10.0 ** (-self.loss_db / 10.0)

    @property
    def transmittance(self) -> float:
        """eta = eta_Bob 10^(-loss / 10) (dimensionless): the probability that a photon sent is detected."""
        return self.receiver_efficiency * self.channel_transmittance

    @property
    def delay_s(self) -> float:
        """One-way propagation delay over the fiber (s)."""
        return self.length_km * FIBER_DELAY_S_PER_KM

    @property
    def ideal(self) -> bool:
        """True when every photon is detected and nothing adds noise (today's channel)."""
        return self.transmittance == 1.0 and self.dark_count == 0.0 and self.misalignment == 0.0 \
            and self.afterpulse == 0.0

    # --- photon-number resolved ----------------------------------------------
    def yield_n(self, n: int) -> float:
        """Y_n (dimensionless): probability of a detection given an n-photon pulse (afterpulses excluded)."""
        return 1.0 - (1.0 - self.dark_count) * (1.0 - self.transmittance) ** n

    def error_n(self, n: int) -> float:
        """e_n (dimensionless): error rate of the detections of n-photon pulses (afterpulses excluded)."""
        miss = (1.0 - self.transmittance) ** n
        y = 1.0 - (1.0 - self.dark_count) * miss
        return 0.5 if y == 0.0 else (self.misalignment * (1.0 - miss) + 0.5 * self.dark_count * miss) / y

    # --- per intensity ---------------------------------------------------------
    def gain(self, mu: float) -> float:
        """Q_mu (dimensionless): detections per pulse of intensity ``mu`` (photons per pulse), afterpulses included."""
        return (1.0 - (1.0 - self.dark_count) * math.exp(-self.transmittance * mu)) * (1.0 + self.afterpulse)

    def error_gain(self, mu: float) -> float:
        """E_mu Q_mu (dimensionless): wrong bits per pulse of intensity ``mu`` (photons per pulse)."""
        miss = math.exp(-self.transmittance * mu)
        direct = 1.0 - (1.0 - self.dark_count) * miss
        return self.misalignment * (1.0 - miss) + 0.5 * self.dark_count * miss + 0.5 * self.afterpulse * direct

    def qber(self, mu: float) -> float:
        """E_mu (dimensionless): quantum bit error rate of intensity ``mu`` (photons per pulse); 1/2 with no
        detections."""
        q = self.gain(mu)
        return 0.5 if q == 0.0 else self.error_gain(mu) / q


IDEAL = LinkModel()
