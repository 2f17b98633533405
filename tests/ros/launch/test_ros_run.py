"""Multi-process ROS runs: agreement with the in-process engine, the recordings, interruption, pacing.

Most tests here check runs the session shares (tests/conftest.py): the three-node run, a process per node,
paced and served live (``three_node_live_run``; its bags, /diagnostics and live view: tests/ros/test_ros_native.py),
and the short ac-step-load, four DERs to a process (``short_ac_step_load_ros``; its recordings:
tests/ros/nodes/test_ros_composition.py).
"""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.ros.recording.mcap_reader import Recording

from helpers import LIVE_STEPS, LIVE_T_END, assert_bit_identical, kill_listed, stop_process, wait_for
from timing import deadline

pytestmark = [pytest.mark.ros, pytest.mark.slow]

THREE_NODE = {"t_end": LIVE_T_END}
#: what a realtime run of LIVE_T_END s may take beyond them on a machine busy with other work (unpaced, these steps
#: take about half a second on a quiet one)
PACED_SLACK_S = deadline(10.0)


def test_three_der_processes_match_the_inproc_run(three_node_live_run, inproc_run):
    inproc, _traffic = inproc_run("three-node", "qsdc", **THREE_NODE)
    assert_bit_identical(three_node_live_run.out, inproc)
    summary = json.loads((three_node_live_run.out / "summary.json").read_text())
    assert summary["engine"] == "ros" and summary["metrics"]["final_phase_error"] == pytest.approx(
        inproc.metrics["final_phase_error"], abs=1e-12)


def test_every_published_packet_is_recorded(three_node_live_run):
    out = three_node_live_run.out
    eve = Recording(out / "eve")
    assert eve.complete and eve.metadata["scenario"] == "three-node"
    links = sorted(eve.topics())
    assert len(links) == 6
    for der in (1, 2, 3):
        log = (out / "logs" / f"der{der}.log").read_text()
        published = {m.group(2): int(m.group(1)) for m in re.finditer(r"published (\d+) packets on (\S+)", log)}
        assert len(published) == 2
        for topic, count in published.items():
            assert eve.count(topic) == count == LIVE_STEPS  # one per step and link


def test_rosbags_decodes_the_channel_and_matrices_equal_what_was_sent(three_node_live_run, inproc_run):
    """Every recorded packet carries, bit for bit, the pair the in-process engine sent on that link at that step
    (its channel hook saw every one)."""
    from rosbags.highlevel import AnyReader

    result, traffic = inproc_run("three-node", "qsdc", **THREE_NODE)
    scenario = result.scenario
    sent = {(step, source, destination): copies for (source, destination), packets in traffic.packets.items()
            for step, copies in packets}
    assert len(sent) == 6 * scenario.n_steps
    seen = []
    with AnyReader([three_node_live_run.out / "eve"]) as reader:
        for connection, _t, raw in reader.messages(connections=reader.connections):
            msg = reader.deserialize(raw, connection.msgtype)
            assert connection.msgtype == "qsdc_msgs/msg/ChannelPacket"
            key = (msg.step, msg.source_der, msg.destination_der)
            first, second = sent[key]
            for twin, expected in ((msg.first_twin, first), (msg.second_twin, second)):
                rho = (np.asarray(twin.real) + 1j * np.asarray(twin.imag)).reshape(twin.dim, twin.dim)
                np.testing.assert_array_equal(rho, expected)
            seen.append(key)
    assert sorted(seen) == sorted(sent)  # each one once


def test_no_channel_field_carries_phi_or_theta():
    from qsdc_msgs.msg import ChannelPacket, DensityMatrix

    assert set(ChannelPacket.get_fields_and_field_types()) == {
        "stamp", "step", "source_der", "destination_der", "first_twin", "second_twin", "auth_tag"}
    assert set(DensityMatrix.get_fields_and_field_types()) == {"dim", "real", "imag"}


def test_shortened_ac_step_load_ros_matches_inproc(short_ac_step_load_ros, short_ac_step_load_inproc):
    # ac-step-load with its events moved early (built from the loaded scenario's data), so a 1 s run sees all three
    assert_bit_identical(short_ac_step_load_ros, short_ac_step_load_inproc)
    assert len(short_ac_step_load_inproc.events) == 3


def test_interrupted_launcher_leaves_no_process_and_a_closed_mcap(tmp_path):
    out = tmp_path / "interrupted"
    plant_log = out / "logs" / "plant.log"
    with open(tmp_path / "launcher.txt", "w") as output:
        # started with SIGINT ignored, as a shell starts a background job (``qsdc run ... &``): the launcher must
        # still stop on it
        launcher = subprocess.Popen([sys.executable, "-m", "qsdc_ros.cli", "run", "three-node", "--engine", "ros",
                                     "--out", str(out), "--set", "t_end=600"], stdout=output,
                                    stderr=subprocess.STDOUT, text=True,
                                    preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    try:
        wait_for("the lockstep under way (the plant's progress)",
                 lambda: plant_log.exists() and "progress" in plant_log.read_text(), 90,
                 lambda: f"; the launcher said:\n{(tmp_path / 'launcher.txt').read_text()[-3000:]}")
        launcher.send_signal(signal.SIGINT)
        # generous: the stop takes its stages' grace (50 s each, the recorders' up to 90 s) on a loaded host
        launcher.wait(timeout=deadline(240))
    finally:
        stop_process(launcher, signal.SIGKILL)
        killed = kill_listed(out / "logs" / "pids.txt")  # what the launcher should have stopped
    assert launcher.returncode == 130
    assert not killed, f"processes of the run still there after the launcher ended: {killed}"
    pids = [int(line.split()[1]) for line in (out / "logs" / "pids.txt").read_text().splitlines()]
    assert len(pids) == 6
    for pid in pids:
        assert not Path(f"/proc/{pid}").exists() or "zombie" in Path(f"/proc/{pid}/status").read_text(), pid
    for name in ("eve", "run"):
        rec = Recording(out / name)
        assert rec.complete, f"{name} was not closed cleanly"
        assert len(rec.messages) > 0


def test_realtime_paces_the_lockstep_to_the_wall_clock(three_node_live_run):
    """The session's three-node run is paced (its trajectories: the first test of this file)."""
    wall_s = json.loads((three_node_live_run.out / "summary.json").read_text())["wall_s"]
    # Never ahead of the wall clock: step k + 1 waits until k + 1 steps of 10 ms have passed since the first, so the
    # steps take at least LIVE_T_END s however fast the machine (a busy one only makes them later). The upper bound
    # holds on a loaded machine too; it only catches pacing far too slow (dt taken in the wrong unit, say).
    assert LIVE_T_END <= wall_s < LIVE_T_END + PACED_SLACK_S, wall_s
