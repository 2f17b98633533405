"""Multi-process ROS runs: agreement with the in-process engine, the recordings, interruption."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rclpy")

from qsdc_ros.engine import run_inproc  # noqa: E402
from qsdc_ros.control.registry import build_controller  # noqa: E402
from qsdc_ros.engine.factory import build_plant  # noqa: E402
from qsdc_ros.engine.result import read_columns_csv  # noqa: E402
from qsdc_ros.ros.launcher import run_scenario  # noqa: E402
from qsdc_ros.ros.mcap_io import Recording  # noqa: E402
from qsdc_ros.scenario import load_scenario  # noqa: E402

pytestmark = pytest.mark.ros

THREE_NODE = {"t_end": "1.5"}


@pytest.fixture(scope="module")
def three_node_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("three-node-ros")
    run_scenario("three-node", "qsdc", THREE_NODE, out)
    return out


def assert_same_trajectories(ros_dir: Path, inproc, tol=1e-9):
    ros = read_columns_csv(ros_dir / "trajectories.csv")
    assert list(ros) == list(inproc.columns)
    for name, values in inproc.columns.items():
        np.testing.assert_allclose(ros[name], values, atol=tol, rtol=0, equal_nan=True, err_msg=name)


def test_three_der_processes_match_the_inproc_run(three_node_run):
    inproc = run_inproc(load_scenario("three-node", THREE_NODE), "qsdc")
    assert_same_trajectories(three_node_run, inproc)
    import json

    summary = json.loads((three_node_run / "summary.json").read_text())
    assert summary["engine"] == "ros" and summary["metrics"]["final_phase_error"] == pytest.approx(
        inproc.metrics["final_phase_error"], abs=1e-12)


def test_every_published_packet_is_recorded(three_node_run):
    eve = Recording(three_node_run / "eve")
    assert eve.complete and eve.metadata["scenario"] == "three-node"
    links = sorted(eve.topics())
    assert len(links) == 6
    for der in (1, 2, 3):
        log = (three_node_run / "logs" / f"der{der}.log").read_text()
        published = {m.group(2): int(m.group(1)) for m in re.finditer(r"published (\d+) packets on (\S+)", log)}
        assert len(published) == 2
        for topic, count in published.items():
            assert eve.count(topic) == count == 150  # one per step and link


def test_rosbags_decodes_the_channel_and_matrices_equal_what_was_sent(three_node_run):
    from rosbags.highlevel import AnyReader

    scenario = load_scenario("three-node", THREE_NODE)
    plant = build_plant(scenario, "qsdc")
    first = plant.measurements(0)
    ctrls = {i: build_controller(scenario, "qsdc", i, first[i]) for i in plant.ids}
    sent = {}
    for step in range(scenario.n_steps):  # the in-process lockstep, keeping every prepared pair
        meas = plant.measurements(step)
        out = {i: ctrls[i].outgoing(step) for i in plant.ids}
        sent.update({(step, i): out[i] for i in plant.ids})
        cmds = {i: ctrls[i].update(meas[i], {j: out[j] for j in meas[i].neighbors}, scenario.settings["dt"])
                for i in plant.ids}
        plant.advance(step, cmds)
    seen = 0
    with AnyReader([three_node_run / "eve"]) as reader:
        for connection, _t, raw in reader.messages(connections=reader.connections):
            msg = reader.deserialize(raw, connection.msgtype)
            assert connection.msgtype == "qsdc_msgs/msg/ChannelPacket"
            pair = sent[(msg.step, msg.source_der)]
            for twin, expected in ((msg.first_twin, pair.first), (msg.second_twin, pair.second)):
                rho = (np.asarray(twin.real) + 1j * np.asarray(twin.imag)).reshape(twin.dim, twin.dim)
                np.testing.assert_array_equal(rho, expected)
            seen += 1
    assert seen == 6 * scenario.n_steps


def test_no_channel_field_carries_phi_or_theta():
    from qsdc_msgs.msg import ChannelPacket, DensityMatrix

    assert set(ChannelPacket.get_fields_and_field_types()) == {
        "stamp", "step", "source_der", "destination_der", "first_twin", "second_twin", "auth_tag"}
    assert set(DensityMatrix.get_fields_and_field_types()) == {"dim", "real", "imag"}


def test_shortened_ac_step_load_ros_matches_inproc(tmp_path):
    # ac-step-load with its events moved early, so a 1 s run still sees all three
    src = Path(load_scenario("ac-step-load").source).read_text()
    text = (src.replace("at: 10 s", "at: 0.3 s").replace("at: 17 s", "at: 0.6 s").replace("at: 20 s", "at: 0.8 s")
            .replace("parameters: ac-networked-microgrid", "parameters: ac-networked-microgrid")
            .replace("name: ac-step-load", "name: ac-step-load-short").replace("t_end: 30 s", "t_end: 1 s"))
    path = tmp_path / "ac-step-load-short.yaml"
    path.write_text(text)
    scenario = load_scenario(str(path))
    out = tmp_path / "ros"
    run_scenario(str(path), "qsdc", {}, out)
    inproc = run_inproc(scenario, "qsdc")
    assert_same_trajectories(out, inproc)
    assert len(inproc.events) == 3
    run = Recording(out / "run")
    assert run.complete and run.count("/qsdc/plant/state") == scenario.n_steps + 1


def test_interrupted_launcher_leaves_no_process_and_a_closed_mcap(tmp_path):
    out = tmp_path / "interrupted"
    env = dict(os.environ)
    launcher = subprocess.Popen([sys.executable, "-m", "qsdc_ros.cli", "run", "three-node", "--engine", "ros",
                                 "--out", str(out), "--set", "t_end=600"], env=env, stderr=subprocess.PIPE,
                                stdout=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:  # until the lockstep is under way
            time.sleep(0.5)
            log = out / "logs" / "plant.log"
            if log.exists() and "progress" in log.read_text():
                break
        else:
            pytest.fail("the run did not start within 90 s")
        launcher.send_signal(signal.SIGINT)
        launcher.wait(timeout=60)
    finally:
        if launcher.poll() is None:
            launcher.kill()
            launcher.wait()
    assert launcher.returncode == 130
    pids = [int(line.split()[1]) for line in (out / "logs" / "pids.txt").read_text().splitlines()]
    assert len(pids) == 6
    for pid in pids:
        assert not Path(f"/proc/{pid}").exists() or "zombie" in Path(f"/proc/{pid}/status").read_text(), pid
    for name in ("eve", "run"):
        rec = Recording(out / name)
        assert rec.complete, f"{name} was not closed cleanly"
        assert len(rec.messages) > 0


def test_realtime_paces_the_lockstep_to_the_wall_clock(tmp_path):
    import json

    out = tmp_path / "rt"
    run_scenario("three-node", "qsdc", {"t_end": "2"}, out, realtime=True, eavesdropper=False, recorder=False)
    summary = json.loads((out / "summary.json").read_text())
    assert 2.0 <= summary["wall_s"] < 3.0  # 200 steps of 10 ms, paced, not faster
    inproc = run_inproc(load_scenario("three-node", {"t_end": "2"}), "qsdc")
    assert_same_trajectories(out, inproc)
