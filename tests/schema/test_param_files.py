"""Broken microgrid parameter and scenario files: one message naming file and key; CLI exit 2."""

import shutil

import pytest

from qsdc_ros.cli import main
from qsdc_ros.scenario import ScenarioError, load_scenario
from qsdc_ros.schema.params import PARAMS_DIR


def make(tmp_path, kind="ac", params_edit=None, scenario_edit=None):
    name = {"ac": ("ac-networked-microgrid", "ac-step-load"), "dc": ("dc-microgrid", "dc-microgrid")}[kind]
    params = tmp_path / "params.yaml"
    text = (PARAMS_DIR / f"{name[0]}.yaml").read_text()
    params.write_text(params_edit(text) if params_edit else text)
    scen_text = (PARAMS_DIR.parent / "scenarios" / f"{name[1]}.yaml").read_text()
    scen_text = scen_text.replace(f"parameters: {name[0]}", "parameters: params.yaml")
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text(scenario_edit(scen_text) if scenario_edit else scen_text)
    return str(scenario), str(params)


def error(path) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    return info.value


def test_copied_files_load(tmp_path):
    for kind in ("ac", "dc"):
        path, _ = make(tmp_path, kind)
        assert load_scenario(path).kind == kind


@pytest.mark.parametrize("kind,edit,key,words", [
    ("ac", lambda s: s.replace("filter_cutoff: 31.41 rad/s", ""), "filter_cutoff", "missing key"),
    ("ac", lambda s: s.replace("droop: 20e-3 Hz/kW}   # paper n_1", "droop: 20e-3 V/A}   #"), "ders.1.droop",
     "wrong unit"),
    ("ac", lambda s: s.replace("inductance: 1.8 mH", "inductance: 1.8 mV"), "coupling.inductance", "unknown unit"),
    ("ac", lambda s: s.replace("  - [15, 1]\n", "  - [15, 99]\n"), "communication[19]", "unknown DER id 99"),
    ("ac", lambda s: s.replace("  - [3, 4]\n", "").replace("  - [6, 7]\n", "").replace("  - [9, 10]\n", "")
     .replace("  - [12, 13]\n", "").replace("  - [15, 1]\n", ""), "communication", "not connected"),
    ("dc", lambda s: s.replace("resistance: 0.0005 Ohm", "resistance: 0.0005 H"), "ders.2.resistance", "wrong unit"),
    ("dc", lambda s: s.replace("pinner_gain: 0.05 rad/V", "pinner_gain: 0.05 rad/Hz"), "pinner_gain", "wrong unit"),
])
def test_broken_parameter_file(tmp_path, kind, edit, key, words):
    path, params = make(tmp_path, kind, params_edit=edit)
    err = error(path)
    assert err.source == params and err.key == key and words in str(err)


@pytest.mark.parametrize("edit,key,words", [
    (lambda s: s.replace("der: 7,", "der: 77,"), "events[2].der", "unknown DER id 77"),
    (lambda s: s.replace("bus: 5,", "bus: 50,"), "events[0].bus", "unknown bus 50"),
    (lambda s: s.replace("power: 40 kW", "power: 40 kV"), "events[0].power", "wrong unit"),
    (lambda s: s.replace("at: 17 s", "time: 17 s"), "events[1]", "unknown key"),
    (lambda s: s.replace("parameters: params.yaml", "parameters: nowhere.yaml"), "parameters", "no parameter file"),
])
def test_broken_scenario_events(tmp_path, edit, key, words):
    path, _ = make(tmp_path, "ac", scenario_edit=edit)
    err = error(path)
    assert err.key.startswith(key) and words in str(err) and str(err).startswith(path)


def test_cli_exit_status_2_names_file_and_key(tmp_path, capsys):
    path, params = make(tmp_path, "ac", params_edit=lambda s: s.replace("pinner_gain: 3 rad/Hz", "pinner_gain: 3"))
    assert main(["run", path, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and params in err and "pinner_gain" in err and "has no unit" in err


def test_params_file_is_found_next_to_a_copied_scenario(tmp_path):
    # a scenario copied elsewhere with a built-in parameter name still works
    src = PARAMS_DIR.parent / "scenarios" / "dc-microgrid.yaml"
    shutil.copy(src, tmp_path / "dc.yaml")
    assert load_scenario(str(tmp_path / "dc.yaml")).spec.params.ids == list(range(1, 10))
