"""The committed sample recordings (rosbag2 bag directories): readable by our reader and by rosbags, faithful to
the run, with every node's /diagnostics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.ros.recording.mcap_reader import Recording

BAGS = Path(__file__).resolve().parents[3] / "bags"
SAMPLES = {"three-node-qsdc": ("three-node", 1000, 6),
           "ac-step-load-short-qsdc": (str(BAGS / "ac-step-load-short.yaml"), 600, 40)}


def test_samples_are_small():
    assert sum(p.stat().st_size for p in BAGS.rglob("*.mcap")) < 5e6


@pytest.mark.parametrize("sample", sorted(SAMPLES))
def test_sample_is_complete_and_counts_match(sample):
    _scenario, steps, links = SAMPLES[sample]
    eve, run = Recording(BAGS / sample / "eve"), Recording(BAGS / sample / "run")
    assert eve.complete and run.complete
    assert len(eve.topics()) == links and all(eve.count(t) == steps for t in eve.topics())
    assert run.count("/qsdc/plant/state") == steps + 1 and run.count("/clock") == steps


@pytest.mark.parametrize("sample", sorted(SAMPLES))
def test_rosbag2_reader_opens_the_bags_with_the_counts_of_their_mcap(sample):
    from rosbags.rosbag2 import Reader

    for bag in ("eve", "run"):
        recording = Recording(BAGS / sample / bag)
        with Reader(BAGS / sample / bag) as reader:
            assert reader.message_count == len(recording.messages)
            assert {c.topic: c.msgcount for c in reader.connections} == {t: recording.count(t)
                                                                          for t in recording.topics()}


@pytest.mark.ros  # the /diagnostics messages are read with rclpy's deserialization
@pytest.mark.parametrize("sample", sorted(SAMPLES))
def test_every_node_of_the_sample_reported_and_ended_ok(sample, capsys):
    from qsdc_ros.cli import main
    from qsdc_ros.plan import load_plan

    assert main(["health", str(BAGS / sample)]) == 0
    nodes = load_plan(BAGS / sample / "plan.yaml").nodes
    assert f"{len(nodes)} nodes reported on /diagnostics; at the end: {len(nodes)} OK" in capsys.readouterr().out


@pytest.mark.parametrize("sample", sorted(SAMPLES))
def test_rosbags_opens_the_sample(sample):
    from rosbags.highlevel import AnyReader

    with AnyReader([BAGS / sample / "eve"]) as reader:
        conn = reader.connections[0]
        _c, _t, raw = next(reader.messages(connections=[conn]))
        msg = reader.deserialize(raw, conn.msgtype)
        rho = (np.asarray(msg.first_twin.real) + 1j * np.asarray(msg.first_twin.imag)).reshape(2, 2)
        assert np.trace(rho).real == pytest.approx(1.0) and np.allclose(rho, rho.conj().T)


@pytest.mark.ros  # the recorded messages are read with rclpy's deserialization
@pytest.mark.parametrize("sample", sorted(SAMPLES))
def test_replot_equals_the_inproc_run(sample, inproc_run):
    from qsdc_ros.ros.tools.replot import result_from_recording

    scenario_name, _steps, _links = SAMPLES[sample]
    result = result_from_recording(BAGS / sample / "run")
    inproc = inproc_run(scenario_name, "qsdc", traffic=False)[0]
    for name, values in inproc.columns.items():
        np.testing.assert_allclose(result.columns[name], values, atol=1e-9, rtol=0, equal_nan=True, err_msg=name)
