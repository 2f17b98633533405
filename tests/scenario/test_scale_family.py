"""The scale family in process: ac-ring at 15, 150 and 1500 DERs, phase-ring against Appendix B, sweeps, plots."""

import json
import math

import numpy as np
import pytest

from qsdc_ros.cli import main
from qsdc_ros.control.convergence_bound import appendix_b_rate, sinc
from qsdc_ros.engine.sweep import sweep
from qsdc_ros.grid.trajectory import Trajectory
from qsdc_ros.metrics import convergence_metrics
from qsdc_ros.scenario.phase_ring import ring_edges
from testbed import bench


@pytest.fixture(scope="session")
def ac_ring_runs(inproc_run):
    """The batched runs of ac-ring at M = 5, 50, 500 (M = 5, ac-ring's default, is tests/engine/test_batched_engine.py's
    too)."""
    return {m: inproc_run("ac-ring", "qsdc", traffic=False, path="batched", microgrids=m)[0] for m in (5, 50, 500)}


@pytest.mark.slow
@pytest.mark.parametrize("m", [5, 50, 500])
def test_ac_ring_restores_frequency_at_every_size(ac_ring_runs, m):
    result = ac_ring_runs[m]
    assert result.engine_path == "batched" and len(result.scenario.spec.params.ids) == 3 * m
    met = result.metrics
    assert met["final_freq_dev_hz"] < 1e-3                          # back at 60 Hz
    (step,) = [s for s in met["events"] if s["events"][0].startswith("load step")]
    assert step["t_event"] == 5.0 and step["restore_s"] is not None and step["restore_s"] < 2.0
    assert 4.99 < met["freq_nadir_time_s"] < 6.0 and met["freq_nadir_dev_hz"] > 1e-3  # the dip at the step


@pytest.mark.slow
def test_ac_ring_plots_envelopes_beyond_thirty_ders(ac_ring_runs, tmp_path):
    paths = ac_ring_runs[50].plot(tmp_path)
    assert [p.name for p in paths] == ["run.png", "communication_graph.png"]
    assert all(p.stat().st_size > 20_000 for p in paths)


@pytest.mark.slow
def test_envelope_is_the_percentiles_across_ders(ac_ring_runs):
    from qsdc_ros.plots.envelope import envelope

    result = ac_ring_runs[50]
    names = [f"f_{i}" for i in result.scenario.spec.params.ids]
    env = envelope(result.columns, names)
    direct = np.array([result.columns[n] for n in names])
    np.testing.assert_allclose(env[:, 0], direct.min(axis=0))
    np.testing.assert_allclose(env[:, 2], np.median(direct, axis=0))
    np.testing.assert_allclose(env[:, 4], direct.max(axis=0))


def test_appendix_b_bound_on_a_ring_is_sinc_eps():
    # L has the eigenvalue 0 for every graph, so mu = sinc(eps) + sinc(2 eps) * 0
    for n in (3, 10, 101):
        out = appendix_b_rate(list(range(1, n + 1)), ring_edges(n), math.pi / 3)
        assert abs(out["laplacian_min_eigenvalue"]) < 1e-12
        assert out["bound_rate"] == pytest.approx(sinc(math.pi / 3), abs=1e-12)
    assert appendix_b_rate([1, 2], [(1, 2)], 1.6)["bound_rate"] is None  # eps >= pi/2: no bound


def test_convergence_metrics_measure_a_known_rate():
    t = np.arange(0, 5.001, 0.01)
    target = 1.0
    cols = {"t": t, "phi_1": target + 0.4 * np.exp(-2.0 * t), "phi_2": target - 0.2 * np.exp(-2.0 * t)}
    out = convergence_metrics(Trajectory.from_columns(cols), [1, 2], target, [(1, 2)])
    assert out["mean_rate"] == pytest.approx(2.0, rel=1e-9) and out["slowest_step_rate"] == pytest.approx(2.0, rel=1e-6)
    assert out["epsilon"] == pytest.approx(0.4) and out["bound_rate"] == pytest.approx(sinc(0.4), rel=1e-12)


@pytest.fixture(scope="session")
def phase_sweep():
    return sweep("phase-ring", [3, 12, 1500], ["qsdc", "qdc"])


@pytest.mark.slow
def test_phase_ring_converges_no_slower_than_the_bound(phase_sweep):
    for controller, rows in phase_sweep.rows.items():
        for row in rows:
            assert row["epsilon"] == pytest.approx(math.pi / 3)
            assert row["bound_rate"] == pytest.approx(sinc(math.pi / 3), abs=1e-9)
            assert row["mean_rate"] > row["bound_rate"], (controller, row)
            assert row["final_phase_error"] < 1e-3
    # QDC (unit weights a'_ij = 1, the bound's setting) decays at least at mu at every step;
    # QSDC's random weights a'_ij = sin(theta_j)/sin(theta_i) let single steps grow the error
    assert all(r["slowest_step_rate"] > r["bound_rate"] for r in phase_sweep.rows["qdc"])


@pytest.mark.slow
def test_sweep_writes_table_json_and_plot(phase_sweep, tmp_path):
    files = phase_sweep.write(tmp_path) + phase_sweep.plot(tmp_path)
    assert [f.name for f in files] == ["sweep.json", "sweep.md", "sweep.png"]
    data = json.loads((tmp_path / "sweep.json").read_text())
    assert data["setting"] == "nodes" and [r["size"] for r in data["rows"]["qdc"]] == [3, 12, 1500]
    assert "Appendix B bound" in (tmp_path / "sweep.md").read_text()


def test_sweep_command_on_ac_ring(tmp_path, capsys):
    assert main(["sweep", "ac-ring", "--sizes", "3,4", "--set", "t_end=6", "--out", str(tmp_path), "-q"]) == 0
    assert "restore time after the step" in capsys.readouterr().out
    assert (tmp_path / "sweep.png").stat().st_size > 10_000


def test_sweep_refuses_a_scenario_that_is_no_family(capsys):
    assert main(["sweep", "three-node", "--sizes", "3"]) == 2
    assert "not a scenario family" in capsys.readouterr().err


@pytest.mark.ros  # composed ROS runs of 9 and 12 DERs
@pytest.mark.slow
def test_bench_scale_json_shape():
    out = bench.bench_scale(t_end=0.05, microgrids=(3, 4), ros_t_end=0.3)
    assert set(out["inproc"]) == {"3", "4"} and set(out["ros"]) == {"3", "4"}
    for r in out["inproc"].values():
        assert {"step_s", "rtf", "setup_s", "rss_mb"} <= set(r) and r["engine_path"] == "batched"
        assert r["rtf"] == pytest.approx(r["dt_s"] / r["step_s"])
    for m, r in out["ros"].items():  # composed ROS runs of 9 and 12 DERs
        assert r["ders"] == 3 * int(m) and r["rtf"] > 0 and r["step_s"] > 0
    assert isinstance(out["exponent"], float) and out["exponent_between"] == [9, 12]
