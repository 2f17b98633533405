"""Per-link sequential test on check-copy failures: an integer CUSUM whose false-alarm rate is computed exactly.

Every checked copy fails (x = 1) or passes (x = 0). Honestly it fails with
probability e0 = p/2 (depolarizing channel, :mod:`qsdc_ros.quantum.channel`);
against a measure-and-prepare eavesdropper with probability at least
e1 = (1 - p) * 7/32 + p/2 (:data:`~qsdc_ros.security.estimation.CHECK_FAILURE_BOUND`,
her forwarded states also cross the noise). The CUSUM of the log-likelihood
ratio of e1 against e0, scaled so that a pass weighs -1, is

    S <- max(0, S + w) on a failure,   S <- max(0, S - 1) on a pass,
    w = round(ln(e1/e0) / ln((1 - e0)/(1 - e1))),

and alarms when S >= H. S is a Markov chain on 0..H-1, so its average run
length (copies until an alarm) is exact (:func:`average_run_length`); H is the
smallest threshold whose false-alarm rate, copies per hour / ARL under e0, is
at most :data:`FALSE_ALARMS_PER_LINK_HOUR`. With p = 0 an honest copy never
fails, and the first failure alarms (false-alarm rate 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .estimation import CHECK_FAILURE_BOUND

#: design target: expected false alarms per directed link and hour of simulated time
FALSE_ALARMS_PER_LINK_HOUR = 1e-6


def average_run_length(failure: float, weight: int, threshold: int) -> float:
    """Expected number of copies until the CUSUM alarms, starting at S = 0 (exact).

    Renewal argument: an excursion from 0 ends back at 0 or with an alarm;
    ARL = E[excursion length] / P(alarm in an excursion), each from one banded
    linear system on the states 1..H-1 (absorbing at 0 and at >= H).

    Parameters
    ----------
    failure : float
        Probability that a copy fails (dimensionless).
    weight : int
        Increment w of S on a failure.
    threshold : int
        Alarm threshold H.

    Returns
    -------
    float
        The average run length in copies (inf when ``failure`` is 0).
    """
    if failure <= 0.0:
        return math.inf
    if weight >= threshold:
        return 1.0 / failure  # the first failure alarms
    n = threshold - 1  # transient states 1..H-1 of one excursion
    q = np.zeros((n, n))
    for s in range(1, threshold):
        if s - 1 >= 1:
            q[s - 1, s - 2] += 1.0 - failure
        if s + weight < threshold:
            q[s - 1, s + weight - 1] += failure
    a = np.eye(n) - q
    to_alarm = np.array([failure if s + weight >= threshold else 0.0 for s in range(1, threshold)])
    hit = np.linalg.solve(a, to_alarm)            # P(alarm before return to 0 | S = s)
    length = np.linalg.solve(a, np.ones(n))       # expected steps to absorption from s
    p_alarm = failure * hit[weight - 1]
    mean_length = 1.0 + failure * length[weight - 1]
    return mean_length / p_alarm


@dataclass(frozen=True)
class CusumDesign:
    """The test of one link, fixed before the run.

    Attributes
    ----------
    honest_failure, attack_failure : float
        e0 and e1 per checked copy (dimensionless).
    weight, threshold : int
        w and H of the integer CUSUM.
    copies_per_hour : float
        Checked copies per link and hour of simulated time, 2 f 3600 / dt.
    false_alarms_per_hour : float
        Exact expected false alarms per link-hour of this design.
    """

    honest_failure: float
    attack_failure: float
    weight: int
    threshold: int
    copies_per_hour: float
    false_alarms_per_hour: float

    def delay_copies(self, failure: float) -> float:
        """Expected checked copies until the alarm when each fails with probability ``failure`` (exact)."""
        return average_run_length(failure, self.weight, self.threshold)


@lru_cache(maxsize=64)
def design_cusum(channel_noise: float, check_fraction: float, dt: float,
                 target: float = FALSE_ALARMS_PER_LINK_HOUR) -> CusumDesign:
    """The CUSUM of a link with depolarizing noise ``channel_noise``, check fraction f and step ``dt`` (s).

    Raises
    ------
    ValueError
        When f is not in (0, 1) or no threshold up to 10^5 meets ``target`` (noise close to the attack rate).
    """
    if not 0.0 < check_fraction < 1.0:
        raise ValueError(f"check_fraction must lie in (0, 1) for a test, got {check_fraction}")
    e0 = channel_noise / 2.0
    e1 = (1.0 - channel_noise) * CHECK_FAILURE_BOUND + e0
    per_hour = 2.0 * check_fraction * 3600.0 / dt
    if e0 == 0.0:
        return CusumDesign(0.0, e1, 1, 1, per_hour, 0.0)
    if e1 <= e0:
        raise ValueError(f"channel noise {channel_noise} hides an eavesdropper: honest failures {e0:.3f} per copy "
                         f"reach her least {e1:.3f}")
    weight = max(1, round(math.log(e1 / e0) / math.log((1.0 - e0) / (1.0 - e1))))

    def rate(h: int) -> float:
        return per_hour / average_run_length(e0, weight, h)

    low, high = 1, weight + 1
    while rate(high) > target:
        low, high = high, 2 * high
        if high > 100_000:
            raise ValueError(f"no CUSUM threshold reaches {target:g} false alarms per link-hour at channel noise "
                             f"{channel_noise}")
    while high - low > 1:  # the rate falls with the threshold
        mid = (low + high) // 2
        low, high = (low, mid) if rate(mid) <= target else (mid, high)
    return CusumDesign(e0, e1, weight, high, per_hour, rate(high))


class CusumMonitor:
    """The running test of one incoming link.

    Parameters
    ----------
    design : CusumDesign
    """

    __slots__ = ("alarmed", "copies", "design", "failures", "statistic")

    def __init__(self, design: CusumDesign):
        self.design = design
        self.statistic = 0
        self.copies = self.failures = 0
        self.alarmed = False

    def observe(self, failed: bool) -> bool:
        """Add one checked copy; True when this copy raises the alarm (once)."""
        self.copies += 1
        if failed:
            self.failures += 1
            self.statistic += self.design.weight
        else:
            self.statistic = max(0, self.statistic - 1)
        if not self.alarmed and self.statistic >= self.design.threshold:
            self.alarmed = True
            return True
        return False
