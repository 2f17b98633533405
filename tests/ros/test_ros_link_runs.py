"""Lossy physical links over ROS: the same trajectories as in process bit for bit, and a link that loses
everything runs to the end (a lost copy never stalls a DER: it is the receiver's herald, not a missing packet)."""

import json

import pytest

from qsdc_ros.engine.inproc import run_inproc
from qsdc_ros.scenario.loader import load_scenario

from helpers import assert_bit_identical, ros_runs

pytestmark = [pytest.mark.ros, pytest.mark.slow]

#: (name, scenario, settings): GYS fiber at 25 km with shots (some repetitions lose copies), and 600 km
#: (transmittance ~1e-14: nothing but dark counts arrives) with shots on a shortened ac-step-load
LOSSY_RUNS = [
    ("three-node-25km", "three-node", {"t_end": "2", "link": "gys", "fiber_km": "25", "shots": "40"}),
    ("ac-step-load-600km", "ac-step-load", {"t_end": "1", "link": "gys", "fiber_km": "600", "shots": "10"}),
]


@pytest.fixture(scope="module")
def lossy_ros_runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("lossy-ros")
    outs = ros_runs([(scenario, "qsdc", settings, root / name, {"ders_per_process": 5})
                     for name, scenario, settings in LOSSY_RUNS])
    return {name: out for (name, *_), out in zip(LOSSY_RUNS, outs, strict=True)}


@pytest.mark.parametrize("name, scenario, settings", LOSSY_RUNS, ids=[r[0] for r in LOSSY_RUNS])
def test_lossy_links_over_ros_give_the_inproc_trajectories_bit_for_bit(lossy_ros_runs, name, scenario, settings):
    inproc = run_inproc(load_scenario(scenario, settings), "qsdc")
    assert inproc.silent_copies  # the runs do lose every copy of a neighbour in some steps
    assert_bit_identical(lossy_ros_runs[name], inproc)
    summary = json.loads((lossy_ros_runs[name] / "summary.json").read_text())
    assert summary["t_end"] == pytest.approx(float(settings["t_end"]))
