"""Trajectories streamed to disk: what is read back, bounded memory, and metrics computed chunk by chunk."""

import tracemalloc

import numpy as np
import pytest

from qsdc_ros import metrics
from qsdc_ros.control.signals import Telemetry
from qsdc_ros.engine import run_inproc
from qsdc_ros.engine.result import TelemetryLog, read_columns_csv, write_columns_csv
from qsdc_ros.grid import trajectory
from qsdc_ros.grid.trajectory import Trajectory, TrajectorySink
from qsdc_ros.scenario import load_scenario


def test_sink_streams_rows_and_reads_them_back(tmp_path):
    rng = np.random.default_rng(3)
    rows = rng.normal(size=(1000, 7))
    rows[5, 2] = np.nan
    sink = TrajectorySink([f"c{k}" for k in range(7)], path=tmp_path / "rows.npy", buffer_bytes=8 * 7 * 64)
    for row in rows:
        sink.append(row)
        np.testing.assert_array_equal(sink.last_row(), row)
    assert len(sink) == 1000 and sink.memory_bytes == 8 * 7 * 64  # 64 rows in memory, whatever the length
    traj = sink.trajectory()
    assert list(traj) == [f"c{k}" for k in range(7)] and traj.n_rows == 1000
    np.testing.assert_array_equal(traj["c2"], rows[:, 2])
    np.testing.assert_array_equal(traj.row(-1), rows[-1])
    np.testing.assert_array_equal(np.load(tmp_path / "rows.npy"), rows)  # a valid .npy file


def test_large_trajectories_are_read_in_chunks(monkeypatch):
    monkeypatch.setattr(trajectory, "LOAD_LIMIT_BYTES", 0)   # never load into memory
    monkeypatch.setattr(trajectory, "CHUNK_BYTES", 8 * 3 * 10)  # chunks of 10 rows
    rows = np.arange(3 * 95, dtype=float).reshape(95, 3)
    sink = TrajectorySink(["a", "b", "c"], buffer_bytes=8 * 3 * 7)
    for row in rows:
        sink.append(row)
    traj = sink.trajectory()
    assert traj._data is None and len(list(traj.chunks(8 * 3 * 10))) == 10
    np.testing.assert_array_equal(traj["b"], rows[:, 1])
    np.testing.assert_array_equal(traj.reduce(["c", "a"], lambda b: b[:, 0] - b[:, 1]), rows[:, 2] - rows[:, 0])
    np.testing.assert_array_equal(traj.rows(40, 45), rows[40:45])


def test_metrics_and_csv_from_chunks_equal_those_in_memory(monkeypatch, tmp_path, inproc_run):
    # the session's batched run (tests/engine/test_batched_engine.py compares it with the per-DER path)
    result = inproc_run("ac-plug-and-play", "qsdc", traffic=False, path="batched", t_end=32)[0]
    scenario = result.scenario
    in_memory = {name: result.columns[name] for name in result.columns}
    expected = metrics.compute(scenario, in_memory)
    monkeypatch.setattr(trajectory, "LOAD_LIMIT_BYTES", 0)
    monkeypatch.setattr(trajectory, "CHUNK_BYTES", 8 * 200 * len(in_memory))  # 200 rows per chunk
    sink = TrajectorySink(list(in_memory))
    for row in zip(*in_memory.values(), strict=True):
        sink.append(row)
    chunked = sink.trajectory()
    assert chunked._data is None
    assert metrics.compute(scenario, chunked) == expected
    write_columns_csv(tmp_path / "a.csv", chunked)
    write_columns_csv(tmp_path / "b.csv", in_memory)
    assert (tmp_path / "a.csv").read_text() == (tmp_path / "b.csv").read_text()
    back = read_columns_csv(tmp_path / "a.csv")
    np.testing.assert_array_equal(back["f_3"], in_memory["f_3"])


def test_metrics_of_a_run_whose_ders_all_went_silent_are_nan_not_an_error():
    """A plant whose DERs all stopped answering (a host cut off) records NaN for them; its outputs must still be
    written (a plant once failed on `zero-size array` here and wrote nothing)."""
    scenario = load_scenario("ac-step-load", {"t_end": "14"})  # the 40 kW step at 10 s
    clean = run_inproc(scenario, "qsdc")
    columns = {name: np.array(clean.columns[name], dtype=float) for name in clean.columns}
    silent = columns["t"] > 12.0
    for name in columns:
        if name.split("_")[0] in ("f", "nP", "phi", "u"):
            columns[name][silent] = np.nan
    m = metrics.compute(scenario, columns)
    assert np.isnan(m["final_sharing_spread"]) and np.isnan(m["final_freq_dev_hz"])
    assert clean.metrics["restore_time_s"][0] is not None and m["restore_time_s"][0] is None  # silent at the end
    assert m["freq_nadir_hz"] == clean.metrics["freq_nadir_hz"] < 60.0  # the nadir came before the silence


def test_plant_rows_view_and_last_row():
    from qsdc_ros.engine.factory import build_plant

    plant = build_plant(load_scenario("ac-step-load"), "qsdc")
    for step in range(3):
        commands = {}
        plant.advance(step, commands)
    assert len(plant.rows) == 4
    np.testing.assert_array_equal(plant.rows[-1], plant.last_row())
    assert plant.rows[0][0] == 0.0 and plant.last_row()[0] == pytest.approx(0.03)
    assert list(plant.columns()) == plant.column_names()


def test_telemetry_log_orders_steps_and_merges_late_arrivals():
    log = TelemetryLog([1, 2], window=3)

    def tel(step, der):
        return Telemetry(step, der, phase=step + der / 10, pinner=0.5, bloch=(1.0, 0.0, 0.0))

    for step, der in [(0, 1), (1, 1), (0, 2), (2, 2), (1, 2), (5, 1), (9, 2), (3, 1), (4, 2)]:
        log.add(tel(step, der))  # (3, 1) and (4, 2) arrive after their rows were written
    assert len(log.late) == 2
    cols = log.columns()
    assert cols["step"].tolist() == [0, 1, 2, 3, 4, 5, 9]
    np.testing.assert_allclose(cols["phase_1"], [0.1, 1.1, np.nan, 3.1, np.nan, 5.1, np.nan])
    np.testing.assert_allclose(cols["phase_2"], [0.2, 1.2, 2.2, np.nan, 4.2, np.nan, 9.2])


@pytest.mark.slow
def test_memory_of_a_run_stays_flat():
    # 150 DERs: rows kept in Python lists grew by ~24 kB (plant) + ~30 kB (telemetry) per step
    scenario = load_scenario("ac-ring", {"microgrids": "50", "t_end": "8"})
    samples = []
    tracemalloc.start()
    try:
        run_inproc(scenario, "qsdc", lambda done, total: samples.append((done, tracemalloc.get_traced_memory()[0])))
    finally:
        tracemalloc.stop()
    (s0, m0), (s1, m1) = samples[4], samples[-1]
    assert s1 - s0 >= 600
    assert m1 - m0 < 256 * 1024, f"traced memory grew {(m1 - m0) / 1024:.0f} kB over {s1 - s0} steps"


def test_from_columns_keeps_a_trajectory_and_stacks_a_dict():
    traj = Trajectory.from_columns({"t": [0.0, 1.0], "x": np.array([2.0, 3.0])})
    assert Trajectory.from_columns(traj) is traj and traj["x"].tolist() == [2.0, 3.0] and traj.n_rows == 2
