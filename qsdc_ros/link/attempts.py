"""How many times a sender prepares each copy per step: ``copy_attempts=auto`` as a number per link.

With A attempts per copy and a step, the receiver keeps the first heralded one (:func:`~.arrivals.copy_arrival`),
so a copy of a step is missing only when none of its A attempts heralds: with p1 the herald probability of one
attempt (transmittance and dark counts), P(miss) = (1 - p1)^A. ``auto`` takes, per link, the fewest A with
P(miss) <= the target (the setting ``copy_miss_target``), at most a cap (the setting's upper bound):

    A = ceil(ln(target) / ln(1 - p1)).

A link that delivers every attempt (p1 = 1) needs one; a link that delivers none (p1 = 0) gets the cap and
misses anyway.
"""

from __future__ import annotations

import math

from ..schema.settings import RunSettings
from .arrivals import copy_arrival
from .model import LinkModel

#: the most attempts ``copy_attempts=auto`` chooses: the setting's upper bound
_LOW, _HIGH = RunSettings.setting("copy_attempts").whole_bounds
assert _HIGH is not None  # the setting is bounded
ATTEMPTS_CAP: int = _HIGH
#: the default target of ``copy_attempts=auto`` (the setting ``copy_miss_target``)
MISS_TARGET: float = RunSettings.default("copy_miss_target")


def miss_probability(arrival_probability: float, attempts: int) -> float:
    """(1 - p1)^A: the probability that none of ``attempts`` attempts of a copy heralds, each with probability
    ``arrival_probability`` (dimensionless)."""
    if attempts < 1:
        raise ValueError(f"attempts must be >= 1, got {attempts}")
    if arrival_probability >= 1.0:
        return 0.0
    if arrival_probability <= 0.0:
        return 1.0
    return math.exp(attempts * math.log1p(-arrival_probability))


def auto_attempts(arrival_probability: float, target: float, cap: int) -> int:
    """The fewest attempts A in [1, ``cap``] whose :func:`miss_probability` is <= ``target``; ``cap`` when even
    ``cap`` attempts miss more often (:func:`misses_target` tells).

    Parameters
    ----------
    arrival_probability : float
        p1, the herald probability of one attempt (dimensionless, in [0, 1]).
    target : float
        The most a step's copy may miss (dimensionless, in (0, 1)).
    cap : int
        The most attempts (>= 1).
    """
    if not 0.0 < target < 1.0:
        raise ValueError(f"target must lie in (0, 1), got {target}")
    if cap < 1:
        raise ValueError(f"cap must be >= 1, got {cap}")
    if not 0.0 <= arrival_probability <= 1.0:
        raise ValueError(f"arrival_probability must lie in [0, 1], got {arrival_probability}")
    if arrival_probability >= 1.0:
        return 1
    if arrival_probability <= 0.0:
        return cap
    guess = math.ceil(math.log(target) / math.log1p(-arrival_probability))
    a = max(1, min(cap, guess))
    # the closed form is exact up to rounding: step to the least A that meets the target as miss_probability says
    while a > 1 and miss_probability(arrival_probability, a - 1) <= target:
        a -= 1
    while a < cap and miss_probability(arrival_probability, a) > target:
        a += 1
    return a


def misses_target(arrival_probability: float, attempts: int, target: float) -> bool:
    """True when ``attempts`` attempts still miss a step's copy more often than ``target``."""
    return miss_probability(arrival_probability, attempts) > target


def model_attempts(model: LinkModel, target: float = MISS_TARGET, cap: int = ATTEMPTS_CAP) -> int:
    """:func:`auto_attempts` on a link ``model``: its herald probability per attempt as
    :func:`~.arrivals.copy_arrival` computes it (transmittance and dark counts)."""
    return auto_attempts(copy_arrival(model).probability, target, cap)
