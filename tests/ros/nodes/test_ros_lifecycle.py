"""Every node is a lifecycle node: a DER of a running ac-plug-and-play deactivated through the standard
lifecycle_msgs services leaves the grid as the scenario's own unplug does, and rejoins when activated."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import yaml

from qsdc_ros.engine import run_inproc
from qsdc_ros.engine.result import read_columns_csv
from qsdc_ros.plan import build_plan
from qsdc_ros.scenario import load_scenario

from helpers import assert_bit_identical, wait_for
from plant_watcher import watched_run
from timing import deadline

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.heavy]

#: the steps (10 ms) at or after which the test deactivates DER 3 (5 s) and activates it again (12 s), and the end
#: (19 s: before the scenario's own first unplug at 20 s)
LEAVE_STEP, BACK_STEP, T_END = 500, 1200, "19 s"


def scenario_file(path, extra_events=()) -> str:
    """ac-plug-and-play ending at :data:`T_END`, with ``extra_events`` (dicts of its ``events`` list) added."""
    data = yaml.safe_load(Path(load_scenario("ac-plug-and-play").source).read_text())
    data["settings"]["t_end"] = T_END
    data["events"] = list(extra_events) + data["events"]
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


def test_a_der_deactivated_mid_run_leaves_the_grid_and_rejoins_when_activated(tmp_path):
    from qsdc_ros.ros.tools.lifecycle_client import LifecycleClient, LifecycleError

    out = tmp_path / "run"
    plan = build_plan(scenario_file(tmp_path / "pnp.yaml"), "qsdc", ders_per_process=5, eavesdropper=False)
    with watched_run(plan, out) as (run, watcher):
        client = LifecycleClient(run.plan, wait_s=deadline(60))
        try:
            assert client.state("der3") == "active"
            watcher.wait_for("the lockstep at 5 s", lambda r: r["step"] >= LEAVE_STEP, 180)
            assert client.change("der3", "deactivate") == "inactive"
            with pytest.raises(LifecycleError, match="refused deactivate"):  # a recorder records the whole run
                client.change("recorder", "deactivate")
            watcher.wait_for("the lockstep at 12 s", lambda r: r["step"] >= BACK_STEP, 180)
            assert client.change("der3", "activate") == "active"
        finally:
            client.close()
        wait_for("the run's outputs", lambda: (out / "summary.json").exists(), 180)
    summary = json.loads((out / "summary.json").read_text())
    plant_log = (out / "logs" / "plant.log").read_text()
    left = int(re.search(r"DER 3 leaves the grid at step (\d+) \(deactivated by its lifecycle\)", plant_log)[1])
    back = int(re.search(r"DER 3 rejoins the grid at step (\d+) \(activated by its lifecycle\)", plant_log)[1])
    assert LEAVE_STEP < left < BACK_STEP < back
    # the plant's events are the scenario's own disconnect and reconnect, at those steps
    events = [e["event"] for e in summary["events"]]
    assert events == [f"Connection(at={left * 0.01!r}, der=3, connected=False)",
                      f"Connection(at={back * 0.01!r}, der=3, connected=True)"], events
    cols = read_columns_csv(out / "trajectories.csv")  # row k: the state at k dt, before step k's events
    assert cols["connected_3"][left] == 1.0 and cols["connected_3"][left + 1] == 0.0
    assert cols["connected_3"][back] == 0.0 and cols["connected_3"][back + 1] == 1.0
    others = [i for i in range(1, 16) if i != 3]
    # secondary control restores 60 Hz without DER 3 before it comes back, and with it by the end
    assert all(abs(cols[f"f_{i}"][back] - 60.0) < 0.01 for i in others)
    assert all(abs(cols[f"f_{i}"][-1] - 60.0) < 0.01 for i in range(1, 16))
    # and the run is, bit for bit, the in-process run of the scenario with those two events in its file
    same = scenario_file(tmp_path / "pnp-events.yaml", [{"type": "disconnect", "at": f"{left * 0.01!r} s", "der": 3},
                                                       {"type": "reconnect", "at": f"{back * 0.01!r} s", "der": 3}])
    assert_bit_identical(out, run_inproc(load_scenario(same), "qsdc"))
