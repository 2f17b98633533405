"""Attacks on intercepted copies: synthetic traffic (core) and recorded ROS runs of every mode."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.eve.attacks import LinkTraffic, measure_copies, run_attacks
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.security.link_keys import LinkKeys

BAGS = Path(__file__).resolve().parents[2] / "bags"


def synthetic(phi: float, packets: int, theta: str, key_seed: int | None = None, seed: int = 0) -> LinkTraffic:
    rng = np.random.default_rng(seed)
    stream = LinkKeys.pre_shared(key_seed, [(1, 2)]).stream(1, 2) if key_seed is not None else None
    copies, truth = [], []
    for step in range(packets):
        th = rng.uniform(0, np.pi) if theta == "random" else np.pi / 2
        shown = phi + (stream.draw(step).phase_key if stream is not None else 0.0)
        rho = qubit_state(th, shown)
        copies.append([rho, rho])
        truth.append(phi)
    return LinkTraffic("1>2", np.arange(packets), np.array(copies), np.array(truth))


def test_measurement_outcomes_follow_born_rule():
    rho = qubit_state(1.1, 0.4)
    states = np.repeat(rho[None], 20000, axis=0)
    for axis, expected in enumerate((np.sin(1.1) * np.cos(0.4), np.sin(1.1) * np.sin(0.4), np.cos(1.1))):
        out = measure_copies(states, np.full(20000, axis), np.random.default_rng(axis))
        assert set(np.unique(out)) <= {-1.0, 1.0}
        assert out.mean() == pytest.approx(expected, abs=0.03)


@pytest.mark.parametrize("phi", [0.3, 0.8, 2.0])
def test_random_theta_does_not_hide_phi_from_the_tomographic_attacker(phi):
    report = run_attacks("qsdc", [synthetic(phi, 1000, "random")], n_copies=2000)
    r = report.results["qsdc"]
    assert r["tomographic"]["mae_rad"] < 0.1
    expected_paper_bias = abs(np.arccos(2 / np.pi * np.cos(phi)) - phi)
    assert r["paper"]["mae_rad"] == pytest.approx(expected_paper_bias, abs=0.06)
    _grid, maes = report.scaling["qsdc"]["tomographic"]
    assert maes[-1] < maes[0] / 5  # error falls with the number of copies (~1/sqrt(N))


def test_the_link_key_hides_phi_from_every_attacker():
    """On each link the estimate is a uniformly random angle: |error| has mean pi/2 and standard deviation
    pi/sqrt(12) = 0.91, so the mean over 32 links is 1.57 +- 0.16 and stays above 1.0 (3.6 sigma)."""
    links = [synthetic(0.2, 400, "random", key_seed=k) for k in range(32)]
    report = run_attacks("qsdc-keyed", links, n_copies=800, window_copies=200)
    r = report.results["qsdc-keyed"]
    assert r["tomographic"]["mae_rad"] > 1.0 and r["tracking"]["mae_rad"] > 1.0
    assert r["paper"]["mae_rad"] == pytest.approx(np.pi / 2 - 0.2, abs=0.1)  # a constant pi/2 answer


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    from helpers import ros_runs

    root = tmp_path_factory.mktemp("attack-recordings")
    # qsdc-keyed's ROS recording is attacked in tests/ros/test_ros_security.py
    runs = {"qdc": ("three-node", {"t_end": "6"}, [1, 2, 3]),
            "dapi": (str(BAGS / "ac-step-load-short.yaml"), {"t_end": "1"}, list(range(1, 16)))}
    paths = {"qsdc": BAGS / "ac-step-load-short-qsdc" / "eve"}
    # each run in one process (`qsdc attack` takes the true values from the run recording), both at once
    outs = ros_runs([(scenario, mode, settings, root / mode,
                      dict(compose=[f"network=plant,der1-{len(ids)},eavesdropper,recorder"]))
                     for mode, (scenario, settings, ids) in runs.items()])
    paths.update({mode: out / "eve" for mode, out in zip(runs, outs, strict=True)})
    return paths


@pytest.mark.ros
@pytest.mark.slow
def test_attack_command_on_recorded_runs_of_every_mode(recordings, tmp_path):
    from qsdc_ros.cli import main

    out = tmp_path / "attack"
    assert main(["attack", *map(str, recordings.values()), "--out", str(out)]) == 0
    modes = json.loads((out / "attack.json").read_text())["modes"]
    assert set(modes) == {"qsdc", "qdc", "dapi"}
    for attackers in modes.values():
        assert {"paper", "tomographic", "tracking"} <= set(attackers)
    assert modes["qsdc"]["tomographic"]["copies"] >= 1000 and modes["qsdc"]["tomographic"]["mae_rad"] < 0.1
    assert modes["qsdc"]["paper"]["mae_rad"] > 0.2
    assert modes["qdc"]["paper"]["copies"] >= 1000
    assert modes["qdc"]["paper"]["mae_rad"] < 0.1 and modes["qdc"]["tomographic"]["mae_rad"] < 0.1
    assert modes["dapi"]["read"]["mae_rad"] == 0.0
    assert (out / "error_vs_copies.png").is_file() and (out / "tracking.png").is_file()


@pytest.mark.ros  # qsdc attack reads recordings with the message classes
def test_attack_refuses_a_run_recording(capsys):
    from qsdc_ros.cli import main

    assert main(["attack", str(BAGS / "three-node-qsdc" / "run")]) == 2
    assert "not an eavesdropper's recording" in capsys.readouterr().err
