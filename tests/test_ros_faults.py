"""A DER killed with SIGKILL mid-run: the plant rides through, the others restore; a restart rejoins."""

from __future__ import annotations

import time

import numpy as np
import pytest

pytest.importorskip("rclpy")

from qsdc_ros.engine.result import read_columns_csv  # noqa: E402
from qsdc_ros.plan import build_plan  # noqa: E402
from qsdc_ros.ros.launcher import RosRun  # noqa: E402

pytestmark = pytest.mark.ros


def test_killed_der_is_ridden_through_and_rejoins_after_restart(tmp_path):
    from qsdc_ros.ros.isolation import free_domain

    out = tmp_path / "kill"
    run = RosRun(build_plan("ac-step-load", "qsdc", {"t_end": "9"}, eavesdropper=False, recorder=False), out)
    progress = {"step": 0}
    events = {}

    def on_progress(done, total):
        progress["step"] = done
        if "killed" not in events and done >= 100:
            run.children["der5"].kill()        # SIGKILL, no goodbye
            events["killed"] = done
        elif "killed" in events and "restarted" not in events and done >= events["killed"] + 150:
            run.restart_der(5)
            events["restarted"] = done

    with free_domain() as domain_id:
        try:
            run.start(domain_id)
            started = time.monotonic()
            run.wait(on_progress)
            wall = time.monotonic() - started
        finally:
            run.stop()
    assert "killed" in events and "restarted" in events, events
    assert "der5" in run.lost or run.children["der5"].returncode is not None
    plant_log = (out / "logs" / "plant.log").read_text()
    assert "DER 5 did not answer" in plant_log and "DER 5 answers again" in plant_log
    cols = read_columns_csv(out / "trajectories.csv")
    t, conn = cols["t"], cols["connected_5"]
    gone = np.flatnonzero(conn == 0)
    assert len(gone) > 50, "DER 5 should count as disconnected for a while"
    assert conn[-1] == 1.0, "the restarted DER 5 should have rejoined"
    f = np.array([cols[f"f_{i}"] for i in range(1, 16)])
    # the others restore the frequency while DER 5 is out, and all do after it is back
    k_out = gone[-1]
    assert np.nanmax(np.abs(f[:, k_out] - 60.0)) < 0.01
    assert np.nanmax(np.abs(f[:, -1] - 60.0)) < 0.01
    assert wall < 240, "nothing hangs"
