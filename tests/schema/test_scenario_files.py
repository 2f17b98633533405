"""Broken scenario files give one clear message naming the file and the key; the settings are one typed, frozen
dataclass read by attribute."""

import dataclasses
import re
import textwrap
from pathlib import Path

import pytest

from qsdc_ros.scenario import ScenarioError, available_scenarios, load_scenario
from qsdc_ros.schema.quantities import QuantityError, parse_quantity
from qsdc_ros.schema.settings import RunSettings

GOOD = """
name: tiny
title: tiny test scenario
kind: phase
controllers: [qsdc, qdc]
settings: {dt: 10 ms, t_end: 1 s, shots: 0, seed: 3, integrator: first-order}
target_phase: 0.5 rad
nodes:
  1: {phase0: 0 rad}
  2: {phase0: 1 rad}
edges: [[1, 2]]
events: []
"""


def write(tmp_path, text):
    path = tmp_path / "scenario.yaml"
    path.write_text(textwrap.dedent(text))
    return str(path)


def error_of(path, overrides=None) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides)
    return info.value


def test_good_file_loads_with_canonical_units(tmp_path):
    s = load_scenario(write(tmp_path, GOOD))
    assert s.settings.dt == pytest.approx(0.01) and s.n_steps == 100 and s.spec.ids == [1, 2]


def test_every_builtin_scenario_loads():
    for name in available_scenarios():
        assert load_scenario(name).name == name


@pytest.mark.parametrize("broken,key,words", [
    (GOOD.replace("t_end: 1 s, ", ""), "settings.t_end", "missing key"),
    (GOOD.replace("dt: 10 ms", "dt: 10 deg"), "settings.dt", "wrong unit"),
    (GOOD.replace("dt: 10 ms", "dt: 10"), "settings.dt", "has no unit"),
    (GOOD.replace("dt: 10 ms", "dt: 10 fortnights"), "settings.dt", "unknown unit"),
    (GOOD.replace("phase0: 1 rad", "phase0: 1 V"), "nodes.2.phase0", "wrong unit"),
    (GOOD.replace("edges: [[1, 2]]", "edges: [[1, 7]]"), "edges[0]", "unknown DER id 7"),
    (GOOD.replace("edges: [[1, 2]]", "edges: []"), "edges", "not connected"),
    (GOOD.replace("events: []", "events: [{type: mixing, at: 1 s, ders: [9], purity: 0.9}]"),
     "events[0].ders", "unknown DER id 9"),
    (GOOD.replace("events: []", "events: [{type: mixing, at: 1 s, ders: [1], purity: 1.9}]"),
     "events[0].purity", "must lie in"),
    (GOOD.replace("kind: phase", "kind: teleport"), "kind", "not one of"),
    (GOOD.replace("controllers: [qsdc, qdc]", "controllers: [qsdc, magic]"), "controllers", "unknown controller"),
    (GOOD.replace("seed: 3", "seed: 3, colour: red"), "settings.colour", "unknown key"),
    (GOOD.replace("seed: 3", "seed: 3, chanel_noise: 0.1"), "settings.chanel_noise",
     "unknown key (did you mean channel_noise?); a phase scenario takes dt, t_end"),
    (GOOD.replace("shots: 0", "shots: lots"), "settings.shots", "expected a whole number, got 'lots'"),
])
def test_each_defect_names_file_and_key(tmp_path, broken, key, words):
    path = write(tmp_path, broken)
    err = error_of(path)
    assert err.source == path and err.key == key and words in str(err)
    assert str(err).startswith(path)


def test_invalid_yaml(tmp_path):
    err = error_of(write(tmp_path, "name: [unclosed"))
    assert "not valid YAML" in str(err)


def test_unknown_scenario_lists_the_known_ones():
    err = error_of("no-such-scenario")
    assert "three-node" in str(err)


def test_overrides(tmp_path):
    path = write(tmp_path, GOOD)
    s = load_scenario(path, {"t_end": "2", "dt": "5 ms", "shots": "100"})
    assert (s.settings.t_end, s.settings.dt, s.settings.shots) == (2.0, 0.005, 100)
    assert error_of(path, {"bogus": "1"}).key == "bogus"
    assert "whole number" in str(error_of(path, {"shots": "1.5"}))
    assert "not one of" in str(error_of(path, {"integrator": "rk4"}))
    assert "must be > 0" in str(error_of(path, {"dt": "0"}))


def test_quantity_parser():
    assert parse_quantity("60 deg", "angle") == pytest.approx(1.0471975511965976)
    assert parse_quantity("1.5e3 W", "power") == 1500.0
    assert parse_quantity(2, "time", bare_ok=True) == 2.0
    with pytest.raises(QuantityError, match=r"is a angle|is a time"):
        parse_quantity("3 s", "angle")


def test_the_settings_are_one_frozen_typed_dataclass(tmp_path):
    s = load_scenario(write(tmp_path, GOOD), {"fiber_km": "25 km", "link": "gys"})
    assert type(s.settings) is RunSettings and s.overrides == {"fiber_km": 25.0, "link": "gys"}
    assert (s.settings.dt, s.settings.shots, s.settings.fiber_km, s.settings.key_mode) == (0.01, 0, 25.0, "stream")
    assert s.settings.changed() == {"fiber_km", "link"} and s.settings.n_steps == s.n_steps == 100
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.settings.dt = 1.0
    ring = load_scenario("ac-ring", {"microgrids": "3"}).settings
    assert isinstance(ring, RunSettings) and ring.microgrids == 3 and type(ring).size_setting() == "microgrids"
    assert RunSettings.size_setting() is None and not hasattr(s.settings, "microgrids")


def test_no_module_reads_the_settings_by_key_but_their_constructor():
    """``grep -rn 'settings\\[\\|settings.get(' qsdc_ros`` finds nothing outside RunSettings' constructor module."""
    root = Path(__file__).resolve().parents[2] / "qsdc_ros"
    read = re.compile(r"settings\[|settings\.get\(")
    found = [f"{path.relative_to(root)}:{n}: {line.strip()}" for path in sorted(root.rglob("*.py"))
             for n, line in enumerate(path.read_text().splitlines(), 1) if read.search(line)]
    assert all(hit.startswith("spec/settings.py:") for hit in found), "\n".join(found)
