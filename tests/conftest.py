"""Shared fixtures: seeded random states, an isolated ROS domain per test."""

from __future__ import annotations

import os

import numpy as np
import pytest

from qsdc_ros.quantum.states import qubit_state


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


@pytest.fixture(scope="session")
def inproc_run():
    """``inproc_run(scenario, controller, **settings)``: an in-process run with its channel traffic captured,
    computed once per session for each (scenario, controller, settings)."""
    from qsdc_ros.engine import run_inproc
    from qsdc_ros.scenario import load_scenario
    from qsdc_ros.security.capture import TrafficCapture

    cache = {}

    def run(scenario: str, controller: str, **settings):
        key = (scenario, controller, tuple(sorted(settings.items())))
        if key not in cache:
            capture = TrafficCapture()
            result = run_inproc(load_scenario(scenario, {k: str(v) for k, v in settings.items()}), controller,
                                channel=capture)
            cache[key] = (result, capture)
        return cache[key]

    return run
