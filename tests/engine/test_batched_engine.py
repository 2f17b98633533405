"""The batched in-process path against the per-DER path (the one the ROS DER nodes run)."""

from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.control.quantum_batch import ThetaStreams
from qsdc_ros.control.quantum_controller import der_rng
from qsdc_ros.engine import run_inproc
from qsdc_ros.eve.intercept_resend import InterceptResend
from qsdc_ros.scenario import load_scenario

TOLERANCE = 1e-12  # the required agreement; the two paths are in fact bit-identical (equal arrays)


def assert_same_run(batched, per_der):
    assert batched.engine_path == "batched" and per_der.engine_path.startswith("per-der")
    for what in ("columns", "telemetry"):
        a, b = getattr(batched, what), getattr(per_der, what)
        assert list(a) == list(b)
        for name in a:
            np.testing.assert_allclose(a[name], b[name], rtol=0, atol=TOLERANCE, equal_nan=True, err_msg=name)
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    assert batched.warnings == per_der.warnings
    assert batched.events == per_der.events


@pytest.fixture(scope="session")
def both_paths(inproc_run):
    """``both_paths(name, controller, **settings)``: the batched and the per-DER run (the session's)."""
    def run(name, controller, **settings):
        return tuple(inproc_run(name, controller, traffic=False, path=path, **settings)[0]
                     for path in ("batched", "per-der"))

    return run


@pytest.mark.parametrize("name", ["ac-step-load", "ac-ring"])
def test_full_runs_equal_the_per_der_path(inproc_run, name):
    # the session's per-DER run (its traffic capture hands every pair on unchanged): the 30 s ac-step-load QSDC
    # run is computed once for this, the attack and the intercept-resend tests
    per_der, _traffic = inproc_run(name, "qsdc")
    batched = inproc_run(name, "qsdc", traffic=False, path="batched")[0]  # ac-ring's: scenario/test_scale_family.py's
    assert_same_run(batched, per_der)
    assert batched.metrics == per_der.metrics


@pytest.mark.parametrize("name,controller,settings", [
    ("ac-plug-and-play", "qsdc", {"t_end": 32}),        # disconnections change the neighbour table
    ("ac-plug-and-play", "dapi", {"t_end": 32}),
    ("ac-mixed", "qsdc", {"t_end": 11}),                 # mixing faults, drawn by the plant
    ("ac-step-load", "qdc", {"t_end": 11}),
    ("ac-step-load", "none", {"t_end": 11}),
    ("dc-microgrid", "qdc", {"t_end": 21}),
    ("three-node", "qsdc", {"t_end": 2, "shots": 100}),  # shots: theta and binomials interleave per DER
    ("two-node-mixed", "qsdc", {}),
    ("phase-ring", "qsdc", {"nodes": 40, "t_end": 2}),
])
def test_every_batched_feature_equals_the_per_der_path(both_paths, name, controller, settings):
    assert_same_run(*both_paths(name, controller, **settings))


def test_pinner_warnings_are_the_same(both_paths, tmp_path):
    scenario = load_scenario("ac-step-load", {"t_end": "11"})
    params = tmp_path / "p.yaml"
    params.write_text(Path(scenario.spec.params.source).read_text()
                      .replace("pinner_gain: 3 rad/Hz", "pinner_gain: 5.5 rad/Hz"))
    path = tmp_path / "s.yaml"
    path.write_text(Path(scenario.source).read_text()
                    .replace("parameters: ac-networked-microgrid", "parameters: p.yaml"))
    s = load_scenario(str(path), {"t_end": "11"})
    batched, per_der = run_inproc(s, "qsdc", path="batched"), run_inproc(s, "qsdc", path="per-der")
    assert batched.warnings and batched.warnings == per_der.warnings


def test_what_is_not_batched_runs_per_der_and_says_why():
    scenario = load_scenario("three-node", {"t_end": "0.2", "integrator": "exact"})
    result = run_inproc(scenario, "qsdc")
    assert result.engine_path == "per-der (the exact Lindblad integrator is not batched)"
    with pytest.raises(ValueError, match="exact Lindblad integrator"):
        run_inproc(scenario, "qsdc", path="batched")
    attacked = run_inproc(load_scenario("three-node", {"t_end": "0.2"}), "qsdc",
                          channel=InterceptResend(links=None, seed=1))
    assert attacked.engine_path == "per-der (an attacker acts on each channel packet)"
    assert run_inproc(load_scenario("three-node", {"t_end": "0.2"}), "qsdc").engine_path == "batched"
    short = load_scenario("three-node", {"t_end": "0.2"})
    assert run_inproc(short, "qsdc-keyed").engine_path == "per-der (per-link keys and check pairs are not batched)"
    noisy = load_scenario("three-node", {"t_end": "0.2", "channel_noise": "0.01"})
    assert run_inproc(noisy, "qsdc").engine_path == "per-der (channel noise is not batched)"


def test_a_sender_sends_its_state_from_before_the_step_on_every_link():
    """DAPI has no per-step cache: an engine that let a DER update before its neighbours read it would
    mix old and new states (the batched path and a ROS run never do)."""
    batched, per_der = (run_inproc(load_scenario("ac-step-load", {"t_end": "0.5"}), "dapi", path=p)
                        for p in ("batched", "per-der"))
    for name in batched.columns:
        np.testing.assert_array_equal(batched.columns[name], per_der.columns[name], err_msg=name)


def test_theta_streams_draw_what_each_der_would_draw():
    streams = ThetaStreams(seed=7, ids=[1, 2, 3], block=5)
    reference = {i: der_rng(7, i) for i in (1, 2, 3)}
    for which in ([0, 1, 2], [1], [0, 2], [0, 1, 2], [2], [2], [0, 1, 2]):  # DERs 1..3, some disconnected
        got = streams.draw(np.array(which))
        want = [reference[k + 1].uniform(0.0, np.pi) for k in which]
        assert got.tolist() == want


def test_theta_streams_skip_an_exact_zero_as_the_per_der_loop_does():
    class Stream:
        def __init__(self, values):
            self.values = list(values)

        def uniform(self, low, high, size):
            out, self.values = self.values[:size], self.values[size:]
            return np.array(out)

    streams = ThetaStreams(seed=0, ids=[1], block=3)
    streams.rngs = [Stream([0.5, 0.0, 1.5, 2.5, 0.7, 0.8, 0.9])]
    assert [float(streams.draw(np.array([0]))[0]) for _ in range(4)] == [0.5, 1.5, 2.5, 0.7]
