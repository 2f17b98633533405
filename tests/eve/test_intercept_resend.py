"""Intercept-resend: unbiased but noisy forwarded states, wrecked control, and a swap test that reveals Eve."""

from __future__ import annotations

import numpy as np
import pytest

from qsdc_ros.control.signals import TwinPair
from qsdc_ros.engine import run_inproc
from qsdc_ros.eve.intercept_resend import InterceptResend, swap_test_failure
from qsdc_ros.quantum.states import bloch_vector, qubit_state
from qsdc_ros.scenario import load_scenario


def test_forwarded_states_are_unbiased_collapsed_and_detectable():
    eve = InterceptResend(seed=3)
    rho = qubit_state(1.2, 0.7)
    pair = TwinPair(rho, rho)
    firsts, seconds = [], []
    for step in range(20000):
        out = eve(step, 1, 2, pair)
        firsts.append(bloch_vector(out.first))
        seconds.append(bloch_vector(out.second))
    firsts, seconds = np.array(firsts), np.array(seconds)
    assert set(np.round(firsts[:, 0], 12)) == {-1.0, 1.0} and np.allclose(firsts[:, 1:], 0, atol=1e-12)
    assert firsts[:, 0].mean() == pytest.approx(bloch_vector(rho)[0], abs=0.02)
    assert seconds[:, 1].mean() == pytest.approx(bloch_vector(rho)[1], abs=0.02)
    assert eve.summary(20000)["swap_test_failure_per_pair"] == pytest.approx(0.25)
    assert swap_test_failure(rho, rho) == pytest.approx(0.0, abs=1e-12)  # honest twins pass


@pytest.mark.slow
def test_intercept_resend_wrecks_control_and_only_on_the_chosen_links(inproc_run):
    # the first 9.9 s: settled from the start (clean: at 60 Hz, sharing equal) and before the load step at 10 s;
    # the attacked run is far from both by then (measured: 0.21 Hz off, sharing spread 1.7)
    settings = {"t_end": "9.9"}
    scenario = load_scenario("ac-step-load", settings)
    clean = inproc_run("ac-step-load", "qsdc", traffic=False, **settings)[0].metrics
    eve = InterceptResend(seed=1)
    attacked = run_inproc(scenario, "qsdc", channel=eve).metrics
    assert clean["final_freq_dev_hz"] < 0.01 and attacked["final_freq_dev_hz"] > 0.05
    assert attacked["final_sharing_spread"] > 0.1
    assert eve.summary(scenario.n_steps)["detected_within_one_step"] > 0.999
    one_link = InterceptResend(links={(1, 2)}, seed=1)
    run_inproc(load_scenario("ac-step-load", {"t_end": "1"}), "qsdc", channel=one_link)
    assert one_link.intercepted == 100


@pytest.mark.ros
@pytest.mark.slow
def test_ros_eavesdropper_intercept_resend_mode(tmp_path, inproc_run):
    from qsdc_ros.engine.result import read_columns_csv
    from qsdc_ros.ros.recording.mcap_reader import Recording

    from helpers import assert_nobody_silent, ros_run

    settings = {"t_end": "2"}
    scenario = load_scenario("three-node", settings)
    # plant, DERs and the eavesdropper (who intercepts and resends) in one process, no run recorder (unread)
    out = ros_run("three-node", "qsdc", settings, tmp_path / "ir", intercept_resend=True,
                  compose=["network=plant,der1-3,eavesdropper"], recorder=False)
    assert_nobody_silent(out)
    cols = read_columns_csv(out / "trajectories.csv")
    attacked = run_inproc(scenario, "qsdc", channel=InterceptResend(seed=scenario.settings.seed))
    for name, values in attacked.columns.items():  # her draws do not depend on arrival order
        np.testing.assert_allclose(cols[name], values, atol=1e-9, rtol=0, err_msg=name)
    clean = inproc_run("three-node", "qsdc", traffic=False, **settings)[0].metrics["final_phase_error"]
    assert attacked.metrics["final_phase_error"] > 5 * clean
    eve = Recording(out / "eve")
    assert eve.metadata["intercept_resend"] == "True"
    assert all(eve.count(t) == 200 for t in eve.topics())  # she still records every original packet
