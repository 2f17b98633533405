"""Shared fixtures: seeded random states, an isolated ROS domain per test, in-process runs computed once per
session; and the skip of the tests that need ROS where rclpy or the qsdc_msgs interfaces are missing."""

from __future__ import annotations

import importlib.util
import os

import numpy as np
import pytest

from qsdc_ros.quantum.states import qubit_state

#: rclpy (the ROS 2 wheels) and the qsdc_msgs interfaces built by ./scripts/setup
ROS_MISSING = next((f"no {name} (./scripts/setup installs it)" for name in ("rclpy", "qsdc_msgs")
                    if importlib.util.find_spec(name) is None), None)


def pytest_collection_modifyitems(config, items):
    """Tests marked ``ros`` or ``requires_ros`` are skipped, one by one, where ROS is missing; the other tests of
    their module still run."""
    if ROS_MISSING is None:
        return
    skip = pytest.mark.skip(reason=ROS_MISSING)
    for item in items:
        if item.get_closest_marker("ros") or item.get_closest_marker("requires_ros"):
            item.add_marker(skip)


def random_qubit(rng: np.random.Generator, mixed: bool) -> np.ndarray:
    """A random pure (or, with ``mixed``, randomly depolarized) qubit density matrix."""
    purity = rng.uniform(0.05, 1.0) if mixed else 1.0
    return qubit_state(rng.uniform(0, np.pi), rng.uniform(-np.pi, np.pi), purity)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture
def ros_domain():
    """A ROS_DOMAIN_ID no other test or run holds, and the environment for child processes."""
    from qsdc_ros.ros.isolation import free_domain

    with free_domain() as domain_id:
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
        yield domain_id, env


def compressed_scenario(path, name: str, times: tuple[float, ...], t_end: str):
    """Write scenario ``name`` with its events moved to ``times`` (s) and ``t_end`` to ``path``; built from the
    loaded file's data, so a renamed key fails here instead of leaving the events where they were."""
    from pathlib import Path

    import yaml

    from qsdc_ros.scenario import load_scenario

    data = yaml.safe_load(Path(load_scenario(name).source).read_text())
    events = data["events"]
    assert len(events) == len(times), f"{name} has {len(events)} events, not {len(times)}"
    for event, at in zip(events, times):
        event["at"] = f"{at} s"
    data["name"], data["settings"]["t_end"] = f"{name}-short", t_end
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    assert sorted({e.at for e in load_scenario(str(path)).spec.events}) == sorted(set(times))
    return path


@pytest.fixture(scope="session")
def short_ac_step_load(tmp_path_factory):
    """ac-step-load with its three events at 0.3, 0.6 and 0.8 s and t_end 1 s (a short ROS run sees them all)."""
    return compressed_scenario(tmp_path_factory.mktemp("scenarios") / "ac-step-load-short.yaml", "ac-step-load",
                               (0.3, 0.6, 0.8), "1 s")


@pytest.fixture(scope="session")
def short_ac_step_load_inproc(short_ac_step_load):
    """The in-process QSDC run of :func:`short_ac_step_load`: what every ROS run of it must reproduce."""
    from qsdc_ros.engine import run_inproc
    from qsdc_ros.scenario import load_scenario

    return run_inproc(load_scenario(str(short_ac_step_load)), "qsdc")


@pytest.fixture(scope="session")
def inproc_run():
    """``inproc_run(scenario, controller, traffic=True, **settings)``: ``(RunResult, TrafficCapture)`` of an
    in-process run, computed once per session for each (scenario, controller, settings).

    With ``traffic`` (the default) the channel traffic is captured (the per-DER path, as over ROS); with
    ``traffic=False`` the capture is None and the run takes the engine's default path, unless the captured run is
    already at hand (the two give the same trajectories bit for bit: tests/test_batched_engine.py). A run that
    several modules need (the 30 s ac-step-load QSDC run) is asked for with the default, so whichever test comes
    first computes it for all."""
    from qsdc_ros.engine import run_inproc
    from qsdc_ros.scenario import load_scenario
    from qsdc_ros.security.capture import TrafficCapture

    captured, plain = {}, {}

    def run(scenario: str, controller: str, traffic: bool = True, **settings):
        key = (scenario, controller, tuple(sorted(settings.items())))
        if key in captured:
            return captured[key]
        loaded = lambda: load_scenario(scenario, {k: str(v) for k, v in settings.items()})  # noqa: E731
        if traffic:
            capture = TrafficCapture()
            captured[key] = (run_inproc(loaded(), controller, channel=capture), capture)
            return captured[key]
        if key not in plain:
            plain[key] = (run_inproc(loaded(), controller), None)
        return plain[key]

    return run


class StepZero:
    """Step 0 of three-node's QSDC run as the in-process engine ran it (the per-DER path, as over ROS)."""

    def __init__(self):
        from qsdc_ros.engine import run_inproc
        from qsdc_ros.engine.factory import build_plant
        from qsdc_ros.engine.result import TelemetryLog
        from qsdc_ros.scenario import load_scenario

        scenario = load_scenario("three-node", {"t_end": "0.01"})  # one step
        self.sent = {}  # (source, destination) -> the TwinPair the engine delivered on that link

        def channel(step, source, destination, pair):
            assert step == 0
            self.sent[source, destination] = pair
            return pair

        self.result = run_inproc(scenario, "qsdc", channel=channel)
        self.measurements = build_plant(scenario, "qsdc").measurements(0)  # the plant's readings: inputs only
        row = list(self.result.telemetry["step"]).index(0)
        #: DER id -> {field: value} of its telemetry after step 0 (phase and pinner in rad, own-qubit Bloch vector)
        self.telemetry = {i: {f: float(self.result.telemetry[f"{f}_{i}"][row]) for f in TelemetryLog.FIELDS}
                          for i in scenario.spec.ids}

    def pairs_to(self, receiver: int) -> dict:
        """Sender -> the pair it sent ``receiver`` at step 0."""
        return {s: pair for (s, r), pair in self.sent.items() if r == receiver}


@pytest.fixture(scope="session")
def three_node_step_zero() -> StepZero:
    """:class:`StepZero`: what a DER node fed three-node's step 0 must answer, from the in-process engine's own
    output (its channel hook and telemetry), not from a second copy of its loop."""
    return StepZero()
