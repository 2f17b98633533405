"""Check pairs in whole runs: intercept-resend caught within the acceptance times, quarantine, no false alarms."""

from __future__ import annotations

import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.eve.detection import alarm_step, detection_report
from qsdc_ros.eve.intercept_resend import ATTACKERS
from qsdc_ros.scenario import load_scenario


def attacked(attacker: str, fraction: float = 1.0, **settings):
    scenario = load_scenario("ac-step-load", {"check_fraction": "0.1", **settings})
    eve = ATTACKERS[attacker]({(1, 2)}, seed=scenario.settings.seed, fraction=fraction)
    return run_inproc(scenario, "qsdc-keyed", channel=eve), eve


@pytest.mark.slow
def test_intercept_resend_on_one_link_is_caught_within_a_second_and_the_run_still_regulates():
    result, eve = attacked("measure")
    assert [(a["link"], a["der"]) for a in result.alarms] == [("1>2", 2)]
    assert result.alarms[0]["t"] <= 1.0
    assert eve.intercepted == 3000  # she keeps going; DER 2 no longer listens
    assert result.metrics["final_freq_dev_hz"] < 0.01 and result.metrics["final_sharing_spread"] < 0.01


@pytest.mark.slow
@pytest.mark.parametrize("attacker,fraction,within", [("estimate", 1.0, 1.0), ("measure", 0.1, 10.0),
                                                       ("estimate", 0.1, 10.0)])
def test_both_attackers_are_caught_in_time(attacker, fraction, within):
    result, _ = attacked(attacker, fraction, t_end=within + 0.5)
    assert [(a["link"], a["der"]) for a in result.alarms] == [("1>2", 2)]
    assert result.alarms[0]["t"] <= within


@pytest.mark.slow
def test_no_false_alarm_on_a_noisy_channel():
    """p = 0.01, f = 0.1: 45 s of ac-step-load on 40 links (half a link-hour, 36000 checked copies of which
    about 180 fail honestly); the design allows 1e-6 alarms per link-hour."""
    scenario = load_scenario("ac-step-load", {"check_fraction": "0.1", "channel_noise": "0.01", "t_end": "45"})
    result = run_inproc(scenario, "qsdc-keyed")
    assert result.alarms == []
    assert result.metrics["final_freq_dev_hz"] < 0.01 and result.metrics["final_sharing_spread"] < 0.01


def test_link_simulation_agrees_with_the_whole_run():
    """The link-level simulation of ``qsdc detect`` runs the DERs' code: an attacked noiseless link alarms at once."""
    assert alarm_step(1, 0.1, 0.0, 0.01, "measure") < 100
    assert alarm_step(1, 0.1, 0.0, 0.01, None, max_steps=20000) is None


def test_detection_report_is_consistent_with_its_exact_figures():
    report = detection_report([0.1, 0.5], channel_noise=0.01, trials=40, link_hours=0.05, failure_pairs=500)
    slow, fast = report.rows
    for row in report.rows:
        assert row["false_alarms_per_hour"] <= 1e-6 and row["measured_alarms"] == 0
        for attacker in ("measure", "estimate"):
            d = row["delay_s"][attacker]
            assert d["median"] < 3 * d["expected"] and d["p95"] < 10 * d["expected"]
    assert fast["delay_s"]["estimate"]["expected"] < slow["delay_s"]["estimate"]["expected"]
    assert slow["delay_s"]["measure"]["expected"] < slow["delay_s"]["estimate"]["expected"]
    assert "| 0.1 |" in report.markdown() and "bound / analytic" in report.markdown()
