"""The paper's four microgrid scenarios: the acceptance criteria, measured by running them."""

import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.scenario import load_scenario


@pytest.fixture
def runs(inproc_run):
    """``runs(name, controller)``: the metrics of the full in-process run, from the session's runs (the 30 s
    ac-step-load QSDC run is the one the attack and intercept-resend tests use too)."""
    shared = {("ac-step-load", "qsdc")}

    def run(name, controller):
        return inproc_run(name, controller, traffic=(name, controller) in shared)[0].metrics

    return run


def meets_step_load_criteria(m):
    return m["final_freq_dev_hz"] < 0.01 and m["final_sharing_spread"] < 0.01


@pytest.mark.slow
def test_ac_step_load_qsdc_restores_and_shares(runs):
    qsdc, none = runs("ac-step-load", "qsdc"), runs("ac-step-load", "none")
    assert meets_step_load_criteria(qsdc)
    assert none["final_freq_dev_hz"] > 0.1                     # droop alone stays off 60 Hz
    assert qsdc["freq_nadir_dev_hz"] > 0.05 and 10.0 <= qsdc["freq_nadir_time_s"] < 10.5  # the dip at 10 s
    changes = qsdc["sharing_change_at_droop_events"]
    assert [c["t_event"] for c in changes] == [17.0, 20.0]
    assert all(c["relative_change"] < 0.01 for c in changes)  # convergence value does not follow the droops
    assert all(r is not None for r in qsdc["restore_time_s"])


@pytest.mark.slow
def test_ac_step_load_dapi_also_restores(runs):
    assert meets_step_load_criteria(runs("ac-step-load", "dapi"))


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["qsdc", "dapi"])
def test_ac_plug_and_play_restores_after_every_event(runs, controller):
    m = runs("ac-plug-and-play", controller)
    assert len(m["events"]) == 4
    for segment in m["events"]:
        assert segment["restore_s"] is not None and segment["restore_s"] < 5.0
        assert segment["sharing_spread_at_end"] < 0.01
    assert m["final_freq_dev_hz"] < 0.01


@pytest.mark.slow
def test_ac_mixed_breaks_qdc_not_qsdc(runs):
    assert meets_step_load_criteria(runs("ac-mixed", "qsdc"))
    qdc = runs("ac-mixed", "qdc")
    assert qdc["final_freq_dev_hz"] > 0.05 or qdc["final_sharing_spread"] > 0.05


@pytest.mark.slow
def test_dc_microgrid(runs):
    qsdc, qdc, none = runs("dc-microgrid", "qsdc"), runs("dc-microgrid", "qdc"), runs("dc-microgrid", "none")
    assert qsdc["final_voltage_dev"] < 0.005 and qsdc["final_sharing_spread"] < 0.05
    assert qdc["final_voltage_dev"] >= 0.005 or qdc["final_sharing_spread"] >= 0.05
    assert none["final_voltage_dev"] > 0.02                    # the uncorrected droop deviation
    ratios = qsdc["droop_to_resistance"]
    assert min(ratios.values()) >= 40 and max(ratios.values()) <= 1600


def test_unsupported_controller_is_refused():
    from qsdc_ros.engine.factory import UnsupportedController

    with pytest.raises(UnsupportedController, match=r"dapi.*dc-microgrid"):
        run_inproc(load_scenario("dc-microgrid"), "dapi")
