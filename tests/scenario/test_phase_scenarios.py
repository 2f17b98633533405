"""The paper's quantum examples, run by the in-process engine with their default settings."""

import numpy as np
import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.eve.single_qubit import run_eve_experiment
from qsdc_ros.scenario import load_scenario


@pytest.mark.parametrize("controller", ["qsdc", "qdc"])
def test_three_node_converges_to_pi_over_3(controller, inproc_run):
    result = inproc_run("three-node", controller, traffic=False)[0]
    scenario = result.scenario
    assert scenario.settings.t_end == 10.0 and scenario.spec.target_phase == pytest.approx(np.pi / 3)
    assert result.metrics["final_phase_error"] < 1e-3
    assert result.metrics["final_phase_spread"] < 1e-3
    # exponential convergence at a rate of at least ~1/s (paper Appendix B)
    err = np.max([np.abs(result.columns[f"phi_{i}"] - np.pi / 3) for i in (1, 2, 3)], axis=0)
    t = result.t
    assert err[np.searchsorted(t, 8.0)] < 2 * np.exp(-8.0) * err[np.searchsorted(t, 0.5)] / np.exp(-0.5)


def test_two_node_mixed_breaks_qdc_not_qsdc():
    scenario = load_scenario("two-node-mixed")
    (event,) = scenario.spec.mixing
    assert event.ders == (2,) and event.purity < 1 and event.probability > 0  # the stated mixing level
    qsdc = run_inproc(scenario, "qsdc").metrics
    qdc = run_inproc(scenario, "qdc").metrics
    assert qsdc["final_phase_error"] < 1e-3
    assert qdc["final_phase_error"] > 0.1


def test_runs_are_deterministic_for_a_seed_and_differ_across_seeds():
    a = run_inproc(load_scenario("three-node", {"t_end": "1"}), "qsdc").columns
    b = run_inproc(load_scenario("three-node", {"t_end": "1"}), "qsdc").columns
    c = run_inproc(load_scenario("three-node", {"t_end": "1", "seed": "2"}), "qsdc").columns
    np.testing.assert_array_equal(a["phi_2"], b["phi_2"])
    assert not np.array_equal(a["phi_2"], c["phi_2"])


@pytest.mark.slow
def test_exact_integrator_converges():
    r = run_inproc(load_scenario("three-node", {"integrator": "exact", "dt": "0.05"}), "qsdc")
    assert r.metrics["final_phase_error"] < 1e-3


def _late_error(controller, shots, seed):
    r = run_inproc(load_scenario("three-node", {"shots": str(shots), "seed": str(seed)}), controller)
    late = r.t > 7.0
    return np.mean([np.abs(r.columns[f"phi_{i}"][late] - np.pi / 3) for i in (1, 2, 3)])


def test_finite_shots_set_a_noise_floor_and_random_theta_raises_it():
    # Each step re-prepares from a fresh N-shot estimate, so the noise is injected every
    # step and relaxes at rate ~K per second: std(phi) ~ (1/sqrt(N)) / sin(phi*) / sqrt(2 K dt)
    # for QDC. QSDC divides by sin(theta_i), which is small for some draws: a higher floor.
    shots, dt, k = 2000, 0.01, 3
    predicted_std = 1 / np.sqrt(shots) / np.sin(np.pi / 3) / np.sqrt(2 * k * dt)
    qdc = np.mean([_late_error("qdc", shots, seed) for seed in (1, 2)])
    qsdc = np.mean([_late_error("qsdc", shots, seed) for seed in (1, 2)])
    assert 0.4 * predicted_std < qdc < 2.0 * predicted_std  # mean |error| = 0.8 std for a Gaussian
    assert qsdc > 2 * qdc


def test_eve_single_qubit_paper_attacker_fails_two_axis_succeeds():
    scenario = load_scenario("eve-single-qubit")
    s = scenario.settings
    assert s.shots == 2000 and s.phase == pytest.approx(np.pi / 6)
    m = run_eve_experiment(s.phase, s.shots, s.trials, s.seed).metrics()
    rnd, eq = m["random_theta"], m["equator"]
    assert rnd["paper_error"] > 0.2 and rnd["paper_mae"] > 0.2
    assert rnd["two_axis_error"] < 0.1 and rnd["two_axis_mae"] < 0.1
    assert eq["paper_error"] < 0.1 and eq["two_axis_error"] < 0.1
    # the paper's attacker converges to arccos((2/pi) cos phi), not to phi
    assert rnd["paper_phi"] == pytest.approx(m["theory"]["paper_attacker_limit_phi"], abs=0.05)
    assert rnd["x"] == pytest.approx(2 / np.pi * np.cos(np.pi / 6), abs=0.06)
