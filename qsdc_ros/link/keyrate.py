"""Asymptotic secret key rate of decoy-state BB84 on a link (GLLP with decoy states).

Lo, Ma, Chen, PRL 94, 230504 (2005), Eq. (1) of Ma, Qi, Zhao, Lo, PRA 72, 012326 (2005):

    R = q { -Q_mu f_EC H2(E_mu) + Q_1 [1 - H2(e_1)] }      (bits per pulse),

with Q_1 = Y_1 mu e^(-mu) the gain of the single-photon pulses and e_1 their error
rate. q is the sifting factor: 1/2 for standard BB84 (bases chosen independently
and uniformly, the convention of Ma et al.'s figures and the default here), ~1 for
efficient BB84 with biased bases. f_EC multiplies only the error-correction
leakage Q_mu H2(E_mu); privacy amplification removes Q_1 H2(e_1).

Decoys:
- ``"infinite"``: Y_1 and e_1 known exactly (the limit of infinitely many decoys);
- ``"vacuum+weak"``: a vacuum and one weak decoy nu (Ma et al. Sec. IV.B, Eqs. (34)
  and (37)), the bounds computed from the expected gains of the channel model:

    Y_1 >= Y_1^L = mu / (mu nu - nu^2) [Q_nu e^nu - Q_mu e^mu nu^2/mu^2 - (mu^2 - nu^2)/mu^2 Y_0],
    e_1 <= e_1^U = (E_nu Q_nu e^nu - Y_0 / 2) / (Y_1^L nu).

The maximum distance does not depend on q; f_EC and e_det decide it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from scipy.optimize import brentq, minimize_scalar

from .model import LinkModel

DECOYS = ("infinite", "vacuum+weak")
#: sifting factor of standard BB84
STANDARD_BB84 = 0.5


def binary_entropy(x: float) -> float:
    """H2(x) = -x log2 x - (1 - x) log2(1 - x) (bits); 0 at 0 and 1, 1 at and beyond 1/2 (no information)."""
    if x <= 0.0:
        return 0.0
    if x >= 0.5:
        return 1.0
    return -x * math.log2(x) - (1.0 - x) * math.log2(1.0 - x)


@dataclass(frozen=True)
class SinglePhotonBounds:
    """What the decoy method certifies of the single-photon pulses of intensity mu.

    Attributes
    ----------
    yield_1 : float
        Y_1 (or its lower bound), detections per single-photon pulse (dimensionless).
    error_1 : float
        e_1 (or its upper bound), error rate of their detections (dimensionless).
    gain_1 : float
        Q_1 = Y_1 mu e^(-mu), single-photon detections per pulse (dimensionless).
    """

    yield_1: float
    error_1: float
    gain_1: float


@dataclass(frozen=True)
class AsymptoticRate:
    """The asymptotic key rate of a link at one signal intensity.

    Attributes
    ----------
    mu : float
        Signal intensity (photons per pulse).
    gain : float
        Q_mu, detections per pulse (dimensionless).
    qber : float
        E_mu (dimensionless).
    single : SinglePhotonBounds
    per_pulse : float
        Secret bits per pulse, clipped at 0 (bits).
    per_second : float
        Secret bits per second at the link's clock (bit/s).
    """

    mu: float
    gain: float
    qber: float
    single: SinglePhotonBounds
    per_pulse: float
    per_second: float


def exact_single_photon(model: LinkModel, mu: float) -> SinglePhotonBounds:
    """Y_1, e_1 and Q_1 of the channel model: the infinite-decoy limit at signal ``mu`` (photons per pulse)."""
    y1 = model.yield_n(1)
    return SinglePhotonBounds(y1, model.error_n(1), y1 * mu * math.exp(-mu))


def vacuum_weak_bounds(model: LinkModel, mu: float, nu: float) -> SinglePhotonBounds:
    """Y_1^L, e_1^U and Q_1^L from a vacuum and a weak decoy ``nu`` (Ma et al. Eqs. (34), (37)); photons per pulse.

    The bounds are clipped to physical values (Y_1 >= 0, e_1 <= 1/2); ``nu`` must be below ``mu``.
    """
    if not 0.0 < nu < mu:
        raise ValueError(f"the weak decoy must lie in (0, mu), got nu = {nu}, mu = {mu}")
    y0 = model.gain(0.0)
    q_mu, q_nu = model.gain(mu), model.gain(nu)
    y1 = mu / (mu * nu - nu * nu) * (q_nu * math.exp(nu) - q_mu * math.exp(mu) * nu * nu / (mu * mu)
                                     - (mu * mu - nu * nu) / (mu * mu) * y0)
    y1 = max(0.0, y1)
    e1 = 0.5 if y1 == 0.0 else min(0.5, (model.error_gain(nu) * math.exp(nu) - 0.5 * y0) / (y1 * nu))
    return SinglePhotonBounds(y1, max(0.0, e1), y1 * mu * math.exp(-mu))


def asymptotic_rate(model: LinkModel, mu: float | None = None, decoys: str = "infinite",
                    sifting: float = STANDARD_BB84, nu: float | None = None) -> AsymptoticRate:
    """The GLLP decoy-state key rate of ``model`` (module docstring).

    Parameters
    ----------
    model : LinkModel
    mu : float, optional
        Signal intensity (photons per pulse); the model's when omitted.
    decoys : {"infinite", "vacuum+weak"}
    sifting : float
        q (dimensionless): 1/2 standard BB84, up to 1 for efficient BB84.
    nu : float, optional
        Weak decoy intensity (photons per pulse) of ``"vacuum+weak"``; the model's decoy when omitted.

    Returns
    -------
    AsymptoticRate
    """
    mu = model.intensities.signal if mu is None else float(mu)
    if decoys == "infinite":
        single = exact_single_photon(model, mu)
    elif decoys == "vacuum+weak":
        single = vacuum_weak_bounds(model, mu, model.intensities.decoy if nu is None else nu)
    else:
        raise ValueError(f"unknown decoys {decoys!r}; choose one of {DECOYS}")
    gain, qber = model.gain(mu), model.qber(mu)
    raw = sifting * (-gain * model.ec_efficiency * binary_entropy(qber)
                     + single.gain_1 * (1.0 - binary_entropy(single.error_1)))
    per_pulse = max(0.0, raw)
    return AsymptoticRate(mu, gain, qber, single, per_pulse, per_pulse * model.clock_hz)


def _raw_rate(model: LinkModel, mu: float, decoys: str, nu: float | None) -> float:
    """The unclipped rate per pulse with q = 1 (what the optimisers search; negative beyond the cut-off)."""
    single = exact_single_photon(model, mu) if decoys == "infinite" else \
        vacuum_weak_bounds(model, mu, model.intensities.decoy if nu is None else nu)
    return -model.gain(mu) * model.ec_efficiency * binary_entropy(model.qber(mu)) \
        + single.gain_1 * (1.0 - binary_entropy(single.error_1))


def _best_signal(model: LinkModel, decoys: str, nu: float | None) -> tuple[float, float]:
    """(mu, unclipped rate per pulse at q = 1) maximising the rate over mu in (nu, 1.5] (photons per pulse).

    A bounded scalar search: the rate is unimodal in mu for these channel models.
    """
    low = 1e-3 if decoys == "infinite" else 1.001 * (model.intensities.decoy if nu is None else nu)
    found = minimize_scalar(lambda mu: -_raw_rate(model, mu, decoys, nu), bounds=(low, 1.5), method="bounded",
                            options={"xatol": 1e-8})
    return float(found.x), -float(found.fun)


def optimal_signal(model: LinkModel, decoys: str = "infinite", sifting: float = STANDARD_BB84,
                   nu: float | None = None) -> AsymptoticRate:
    """The rate at the signal intensity (photons per pulse) that maximises it; 0 where no intensity gives a key."""
    return asymptotic_rate(model, _best_signal(model, decoys, nu)[0], decoys, sifting, nu)


def max_distance(positive_at: Callable[[float], float], low_km: float = 0.0, high_km: float = 2000.0,
                 tol_km: float = 1e-3) -> float:
    """The longest fiber (km) at which ``positive_at(length_km)`` is still > 0, by bracketing and root finding.

    ``positive_at`` must be positive at ``low_km`` (else 0 is returned) and change sign once; when it is
    still positive at ``high_km``, ``high_km`` is returned.
    """
    if positive_at(low_km) <= 0.0:
        return 0.0
    if positive_at(high_km) > 0.0:
        return high_km
    return brentq(positive_at, low_km, high_km, xtol=tol_km)


def asymptotic_max_distance(model: LinkModel, decoys: str = "infinite", nu: float | None = None,
                            optimise_signal: bool = True) -> float:
    """The longest fiber (km) with a positive asymptotic rate, the signal intensity optimised at each length."""
    def rate(length_km: float) -> float:
        at = model.at(length_km)
        return _best_signal(at, decoys, nu)[1] if optimise_signal else _raw_rate(at, at.intensities.signal, decoys, nu)
    return max_distance(rate)
