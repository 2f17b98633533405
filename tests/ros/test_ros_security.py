"""Per-link keys and check pairs over ROS: the same run and the same alarms as in process, and a recording that
hides every phase."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.engine.result import read_columns_csv
from qsdc_ros.eve.intercept_resend import ATTACKERS
from qsdc_ros.scenario import load_scenario

from helpers import assert_bit_identical, assert_nobody_silent, ros_run, ros_runs

pytestmark = [pytest.mark.ros, pytest.mark.slow]
KEYED = "qsdc-keyed"


CHECKED = {"t_end": "3", "check_fraction": "0.1"}


@pytest.fixture(scope="module")
def attacked(tmp_path_factory):
    """attacker -> the output folder of its intercept-resend run on link 1>2 (both runs at once). Plant, DERs and
    the attacker (the eavesdropper) in one process: what is checked does not depend on the layout (a process per
    node: the attacked BB84 run of tests/ros/test_ros_bb84.py)."""
    root = tmp_path_factory.mktemp("check-pairs")
    outs = ros_runs([("three-node", KEYED, CHECKED, root / attacker,
                      dict(intercept_resend=True, attacker=attacker, intercept_links="1>2",
                           compose=["network=plant,der1-3,eavesdropper"], recorder=False))
                     for attacker in sorted(ATTACKERS)])
    return dict(zip(sorted(ATTACKERS), outs, strict=True))


@pytest.mark.parametrize("attacker", sorted(ATTACKERS))
def test_check_pairs_catch_intercept_resend_over_ros_as_in_process(attacked, attacker):
    out = attacked[attacker]
    scenario = load_scenario("three-node", CHECKED)
    inproc = run_inproc(scenario, KEYED, channel=ATTACKERS[attacker]({(1, 2)}, seed=scenario.settings.seed))
    assert_bit_identical(out, inproc)
    alarms = json.loads((out / "summary.json").read_text())["alarms"]
    assert alarms == inproc.alarms and [a["link"] for a in alarms] == ["1>2"]
    assert alarms[0]["t"] < 1.0  # caught within 1 s of simulated time
    assert re.search(r"\[qsdc_der2\]: eavesdropper alarm on link 1>2", (out / "logs" / "network.log").read_text())


def test_per_link_keys_leave_an_eavesdropper_guessing_on_the_ros_recording(tmp_path, inproc_run):
    from qsdc_ros.cli import main

    settings = {"t_end": "6"}
    # the whole run in one process (a process per node: tests/ros/test_ros_bb84.py); `qsdc attack` takes the true
    # phases from the run recording
    run = ros_run("three-node", KEYED, settings, tmp_path / "keyed",
                  compose=["network=plant,der1-3,eavesdropper,recorder"])
    assert_nobody_silent(run)
    ros = read_columns_csv(run / "trajectories.csv")
    plain = inproc_run("three-node", "qsdc", traffic=False, **settings)[0]  # the keys change nothing of the control
    for name, values in plain.columns.items():
        np.testing.assert_allclose(ros[name], values, atol=1e-12, rtol=0, err_msg=name)
    assert main(["attack", str(run / "eve"), "--out", str(tmp_path / "attack")]) == 0
    attackers = json.loads((tmp_path / "attack" / "attack.json").read_text())["modes"][KEYED]
    for name in ("tomographic", "tracking", "difference"):
        assert attackers[name]["mae_rad"] >= 1.0, (name, attackers[name])
