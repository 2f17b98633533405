"""The per-link CUSUM: exact run lengths against simulation, the false-alarm design, the monitor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from qsdc_ros.security.sequential_test import (
    FALSE_ALARMS_PER_LINK_HOUR,
    CusumDesign,
    CusumMonitor,
    average_run_length,
    design_cusum,
)


@pytest.mark.parametrize("failure,weight,threshold", [(0.08, 5, 12), (0.03, 15, 30), (0.3, 2, 3)])
def test_exact_average_run_length_matches_simulation(failure, weight, threshold):
    rng = np.random.default_rng([weight, threshold])
    design = CusumDesign(failure, 0.5, weight, threshold, 1.0, 0.0)
    runs = []
    for _ in range(4000):
        monitor = CusumMonitor(design)
        n = 1
        while not monitor.observe(rng.random() < failure):
            n += 1
        runs.append(n)
    exact = average_run_length(failure, weight, threshold)
    assert abs(np.mean(runs) - exact) < 5 * np.std(runs) / math.sqrt(len(runs))  # run lengths ~ geometric


def test_one_failure_alarms_when_the_weight_reaches_the_threshold():
    assert average_run_length(0.25, 3, 3) == pytest.approx(4.0)
    assert average_run_length(0.0, 3, 5) == math.inf


def test_design_meets_the_false_alarm_target_with_the_least_threshold():
    d = design_cusum(0.01, 0.1, 0.01)
    assert d.honest_failure == 0.005 and d.attack_failure == pytest.approx(0.99 * 7 / 32 + 0.005)
    assert d.copies_per_hour == pytest.approx(72000)
    assert d.false_alarms_per_hour <= FALSE_ALARMS_PER_LINK_HOUR
    looser = d.copies_per_hour / average_run_length(0.005, d.weight, d.threshold - 1)
    assert looser > FALSE_ALARMS_PER_LINK_HOUR
    # the weight is the log-likelihood ratio of a failure over that of a pass
    assert d.weight == round(math.log(d.attack_failure / 0.005) / math.log(0.995 / (1 - d.attack_failure)))
    assert d.delay_copies(d.attack_failure) < 60  # under a second of checks at f = 0.1


def test_noiseless_design_alarms_on_the_first_failure():
    d = design_cusum(0.0, 0.1, 0.01)
    assert (d.weight, d.threshold, d.false_alarms_per_hour) == (1, 1, 0.0)
    monitor = CusumMonitor(d)
    assert not any(monitor.observe(False) for _ in range(1000))
    assert monitor.observe(True) and monitor.alarmed and not monitor.observe(True)  # alarms once


def test_design_refuses_what_it_cannot_do():
    with pytest.raises(ValueError, match="hides an eavesdropper"):
        design_cusum(1.0, 0.1, 0.01)
    with pytest.raises(ValueError, match="check_fraction"):
        design_cusum(0.01, 0.0, 0.01)
