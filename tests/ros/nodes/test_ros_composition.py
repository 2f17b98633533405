"""DER nodes composed into processes: the same trajectories as in process, and faults that take down one process."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.engine.result import read_columns_csv
from qsdc_ros.plan import build_plan, load_plan, topics
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.scenario import load_scenario

from helpers import assert_bit_identical
from plant_watcher import watched_run

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_composed_short_ac_step_load_records_every_packet_and_state(short_ac_step_load_ros, short_ac_step_load):
    """The session's short ac-step-load run, four DERs to a process (its trajectories: ros/launch/test_ros_run.py):
    the processes the plan composed, and every packet and plant state recorded."""
    out = short_ac_step_load_ros
    plan = load_plan(out / "plan.yaml")
    assert sorted(p for p in plan.processes if p.startswith("ders")) == ["ders1-4", "ders13-15", "ders5-8",
                                                                           "ders9-12"]
    assert sorted(p.name for p in (out / "logs").glob("ders*.log")) == ["ders1-4.log", "ders13-15.log",
                                                                        "ders5-8.log", "ders9-12.log"]
    eve, run = Recording(out / "eve"), Recording(out / "run")
    steps = load_scenario(str(short_ac_step_load)).n_steps
    assert eve.complete and len(eve.topics()) == 40 and all(eve.count(t) == steps for t in eve.topics())
    assert run.complete and run.count(topics.PLANT_STATE) == steps + 1


def test_the_whole_run_in_one_process_is_bit_identical_and_records_everything(three_node_all_in_one, inproc_run):
    assert_bit_identical(three_node_all_in_one, inproc_run("three-node", "qsdc", traffic=False, t_end=1)[0])
    eve = Recording(three_node_all_in_one / "eve")
    assert eve.complete and len(eve.topics()) == 6 and all(eve.count(t) == 100 for t in eve.topics())
    assert Recording(three_node_all_in_one / "run").count(topics.PLANT_STATE) == 101


def test_ders_in_one_process_are_nodes_with_their_own_registers(three_node_all_in_one):
    logs = three_node_all_in_one / "logs"
    assert sorted(p.name for p in logs.glob("*.log")) == ["everything.log"]
    log = (logs / "everything.log").read_text()
    for der in (1, 2, 3):  # each node logs its own links under its own name
        published = re.findall(rf"\[qsdc_der{der}\]: published (\d+) packets on (\S+)", log)
        assert len(published) == 2 and all(int(n) == 100 for n, _ in published)
        assert all(topic.startswith(f"/qsdc/channel/der{der}_to_") for _, topic in published)


@pytest.mark.heavy
def test_a_killed_process_of_five_ders_is_ridden_through_and_its_ders_rejoin_after_restart(tmp_path):
    out = tmp_path / "kill"
    # long enough never to end first: the test stops the run once it has seen what it checks
    plan = build_plan("ac-step-load", "qsdc", {"t_end": "600"}, ders_per_process=5, eavesdropper=False,
                      recorder=False)
    victims, others = range(6, 11), [i for i in range(1, 16) if not 6 <= i <= 10]
    connected = lambda row, ids: all(row[f"connected_{i}"] == 1.0 for i in ids)  # noqa: E731
    gone = lambda row, ids: all(row[f"connected_{i}"] == 0.0 for i in ids)  # noqa: E731
    restored = lambda row, ids: all(abs(row[f"f_{i}"] - 60.0) < 0.01 for i in ids)  # noqa: E731
    with watched_run(plan, out) as (run, watcher):
        watcher.wait_for("the lockstep under way", lambda r: r["step"] >= 200, 180)
        assert run.process_of_der(6) == "ders6-10"
        # no Fast DDS shared memory: a process restarted into a dead one's shared-memory port never hears again
        maps = Path(f"/proc/{run.children['ders6-10'].pid}/maps").read_text()
        assert "/dev/shm/fastrtps" not in maps
        run.children["ders6-10"].kill()  # SIGKILL, no goodbye
        watcher.wait_for("DERs 6-10 counted as disconnected", lambda r: gone(r, victims), 120)
        out_row = watcher.wait_for("the other ten restoring 60 Hz without them",
                                   lambda r: gone(r, victims) and connected(r, others) and restored(r, others), 120)
        run.restart("ders6-10")
        watcher.wait_for("DERs 6-10 back", lambda r: connected(r, range(1, 16)), 180)
        back_row = watcher.wait_for("all fifteen at 60 Hz", lambda r: restored(r, range(1, 16)), 120)
    assert out_row["step"] < back_row["step"]
    plant_log = (out / "logs" / "plant.log").read_text()
    for der in victims:
        assert f"DER {der} did not answer" in plant_log and f"DER {der} answers again" in plant_log
    for der in others:  # only the killed process's nodes went down
        assert f"DER {der} did not answer" not in plant_log
    cols = read_columns_csv(out / "trajectories.csv")  # what the plant did until it was stopped
    assert all(np.all(cols[f"connected_{i}"] == 1.0) for i in others)
    assert all(np.any(cols[f"connected_{i}"] == 0.0) and cols[f"connected_{i}"][-1] == 1.0 for i in victims)


def test_the_150_der_ring_over_ros_is_bit_identical_to_the_batched_engine(ring_150_ros, ring_scenario, inproc_run):
    """ac-ring of 50 microgrids (150 DER nodes, 50 to a process) with its load step inside a 0.3 s run. (The
    ring of 5 is ac-step-load's network, whose composed run is above.)"""
    inproc = inproc_run(str(ring_scenario), "qsdc", traffic=False, path="batched", microgrids=50)[0]
    assert inproc.engine_path == "batched" and inproc.events and all(t == 0.2 for t, _ in inproc.events)
    assert_bit_identical(ring_150_ros, inproc)
    eve = Recording(ring_150_ros / "eve")  # every link, both ways, one packet a step (nobody disconnects)
    links = inproc.scenario.spec.params.communication
    assert eve.complete and {t: eve.count(t) for t in eve.topics()} == {
        topics.channel_topic(a, b): inproc.scenario.n_steps for i, j in links for a, b in ((i, j), (j, i))}


def test_mv_oberrhein_over_ros_is_bit_identical_to_in_process(mv_oberrhein_ros, short_mv_oberrhein, inproc_run):
    """The 153-DER benchmark grid, 51 DER nodes to a process, with its load step and DER loss inside a 0.4 s run."""
    inproc = inproc_run(str(short_mv_oberrhein), "qsdc", traffic=False)[0]
    assert len(inproc.scenario.spec.ids) == 153 and [t for t, _ in inproc.events] == [0.2, 0.3]
    ros = assert_bit_identical(mv_oberrhein_ros, inproc)
    lost = inproc.scenario.spec.events[1].der
    assert ros[f"connected_{lost}"][-1] == 0.0 and ros[f"connected_{lost}"][0] == 1.0
