"""Runs over physical links: the ideal default unchanged bit for bit, loss in expectation and with shots, silence."""

from dataclasses import replace

import numpy as np
import pytest

from qsdc_ros.control.quantum_controller import QuantumController
from qsdc_ros.control.signals import Measurement, identical_twins
from qsdc_ros.engine.inproc import run_inproc
from qsdc_ros.link.arrivals import CopyArrival, arrival_rng, copy_arrival, sample_pair
from qsdc_ros.link.scenario_links import link_model
from qsdc_ros.quantum.measurement import readout_qsdc
from qsdc_ros.quantum.register import LocalRegister
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.scenario.loader import load_scenario
from qsdc_ros.schema.errors import ScenarioError


def _over(profile: str, km: float):
    """three-node's settings with every link ``profile`` at ``km`` of fiber."""
    return replace(load_scenario("three-node").settings, link=profile, fiber_km=km)


def _columns_equal(a, b) -> bool:
    return list(a) == list(b) and all(np.array_equal(np.asarray(a[k]), np.asarray(b[k]), equal_nan=True) for k in a)


@pytest.mark.parametrize("name, controller, t_end", [("three-node", "qsdc", "10"), ("ac-step-load", "qsdc", "2"),
                                                     ("dc-microgrid", "qsdc", "2")])
def test_the_ideal_link_at_any_length_is_todays_channel_bit_for_bit(name, controller, t_end):
    today = run_inproc(load_scenario(name, {"t_end": t_end}), controller)
    for sets in ({"fiber_km": "0"}, {"link": "ideal", "fiber_km": "600"}):
        run = run_inproc(load_scenario(name, {"t_end": t_end, **sets}), controller)
        assert run.engine_path == today.engine_path  # still batched where it was
        assert _columns_equal(run.columns, today.columns) and _columns_equal(run.telemetry, today.telemetry)
        assert not run.silent_copies


def _measurement(step, neighbours):
    return Measurement(step, 0.01 * step, 1, True, tuple(neighbours), 0.3, 1.0, 0.0, 0.0, 1.0)


def test_exact_expectation_over_arrivals_is_the_weighted_mixture_of_registers():
    """One QSDC step over two lossy links, against the four arrival patterns evolved and weighted by hand."""
    arrivals = {2: CopyArrival(0.3, 0.9, 0.01), 3: CopyArrival(0.8, 1.0, 0.0)}
    sent = {2: identical_twins(qubit_state(1.1, 0.4)), 3: identical_twins(qubit_state(0.7, -0.2))}
    for integrator in ("first-order", "exact"):
        c = QuantumController(1, "qsdc", 0.1, seed=5, integrator=integrator, theta0=0.9, arrivals=arrivals)
        own = c.outgoing(0).first
        c.update(_measurement(0, (2, 3)), sent, 0.01)
        held = {j: arrivals[j].state(sent[j].first) for j in sent}
        rho = sum(w * LocalRegister(own, [held[j] for j, got in zip((2, 3), pattern, strict=True) if got])
                  .evolve(0.3 - 0.1, 0.01, integrator)
                  for pattern, w in [((True, True), 0.24), ((True, False), 0.06), ((False, True), 0.56),
                                     ((False, False), 0.14)])
        assert c.phase == pytest.approx(readout_qsdc(2 * rho[1, 0].real, 2 * rho[1, 0].imag), abs=1e-12)
        assert not c.silent_steps  # exact expectations: nobody is ever silent


def test_a_link_that_loses_everything_is_a_silent_neighbour_with_shots():
    """Transmittance ~0 and no dark counts: with shots, every step counts the neighbour silent and the step is the
    register without it; in expectation, the same (a missing copy acts as the own qubit)."""
    gone = {2: CopyArrival(1e-300, 1.0, 0.0)}
    sent = {2: identical_twins(qubit_state(1.1, 0.4))}
    for shots in (0, 50):
        lossy = QuantumController(1, "qsdc", 0.1, seed=5, shots=shots, theta0=0.9, arrivals=gone)
        alone = QuantumController(1, "qsdc", 0.1, seed=5, shots=shots, theta0=0.9)
        for step in range(5):
            lossy.outgoing(step), alone.outgoing(step)
            lossy.update(_measurement(step, (2,)), sent, 0.01)
            alone.update(_measurement(step, ()), {}, 0.01)
            assert lossy.phase == pytest.approx(alone.phase, abs=1e-12)
        assert lossy.silent_steps == ({} if shots == 0 else {2: 5})


def test_lossy_runs_reach_the_end_and_count_silence_as_the_arrival_streams_say():
    """600 km of GYS fiber (transmittance ~1e-14, copies ~ dark counts): three-node runs to its end; with shots every
    link's silent steps are exactly those in which its stream heralded no copy in any repetition."""
    sets = {"t_end": "2", "link": "gys", "fiber_km": "600"}
    exact = run_inproc(load_scenario("three-node", sets), "qsdc")
    assert exact.columns["t"][-1] == pytest.approx(2.0) and exact.engine_path.startswith("per-der")
    shots = 20
    scenario = load_scenario("three-node", {**sets, "shots": str(shots)})
    run = run_inproc(scenario, "qsdc")
    assert np.all(np.isfinite(np.asarray(run.columns["t"])))
    seed, expected = scenario.settings.seed, {}
    for i, j in [(1, 2), (2, 1), (2, 3), (3, 2), (1, 3), (3, 1)]:
        arrival = copy_arrival(link_model(scenario.settings, i, j))
        n = sum(sample_pair(arrival, shots, arrival_rng(seed, i, j, step)).silent for step in range(200))
        if n:
            expected[f"{i}>{j}"] = n
    assert run.silent_copies == expected and sum(expected.values()) > 1000  # nearly every step of every link


def test_loss_costs_accuracy_and_distance_costs_more():
    """The three-node phase error after 10 s grows with the fiber: 0 km < 50 km < 150 km of GYS fiber."""
    errors = []
    for km in ("0", "50", "150"):
        run = run_inproc(load_scenario("three-node", {"link": "gys", "fiber_km": km}), "qsdc")
        errors.append(run.metrics["final_phase_error"])
    assert errors[0] < errors[1] < errors[2]


def test_check_pairs_over_lossy_links_are_refused_with_one_line():
    scenario = load_scenario("three-node", {"link": "gys", "fiber_km": "10", "check_fraction": "0.1"})
    with pytest.raises(ScenarioError, match=r"check_fraction.*check pairs over links that lose copies"):
        run_inproc(scenario, "qsdc-keyed")


@pytest.mark.parametrize("sets, text", [({"fiber_km": "-1"}, "fiber_km.*must lie in"),
                                        ({"fiber_km": "3 s"}, "fiber_km"),
                                        ({"link": "nope"}, "link.*not a link profile.*gys")])
def test_bad_link_settings_name_the_setting(sets, text):
    with pytest.raises(ScenarioError, match=text):
        load_scenario("three-node", sets)


def test_the_link_report_agrees_with_each_profiles_reach():
    """Key rates fall with the fiber; a rate is positive exactly below the profile's reach (asymptotic and
    finite-key); QSDC's heralded copies are twice the per-copy herald probability; JSON keeps every row."""
    import json

    from qsdc_ros.link.report import link_report

    report = link_report(["gys", "snspd-ull"], (1.0, 50.0, 120.0, 300.0, 450.0), dt=0.01, shots=10)
    for reach in report.reach:
        rows = [r for r in report.rows if r.profile == reach.profile]
        rates = [r.asymptotic_bps for r in rows]
        assert rates == sorted(rates, reverse=True)
        for r in rows:
            assert (r.asymptotic_bps > 0) == (r.length_km < reach.asymptotic_km), r
            assert (r.finite_bps > 0) == (r.length_km < reach.finite_km), r
            assert r.copies_per_step == pytest.approx(2 * (r.transmittance + (1 - r.transmittance) *
                                                            link_model(_over(r.profile, r.length_km),
                                                                       1, 2).dark_count))
            assert r.photons_per_s == pytest.approx(2 * 10 / 0.01)
    assert len(json.loads(report.to_json())["rows"]) == 10
    assert "longest fiber with a key: gys 142.2 km" in report.table()


def test_attempts_per_copy_raise_the_herald_probability_as_independent_tries():
    model = link_model(_over("snspd-ull", 100.0), 1, 2)
    once = copy_arrival(model)
    for attempts in (1, 7, 1000):
        got = copy_arrival(model, attempts)
        assert got.probability == pytest.approx(1 - (1 - once.probability) ** attempts, rel=1e-12)
        assert got.photon_fraction == once.photon_fraction and got.misalignment == once.misalignment
    with pytest.raises(ValueError, match="attempts must be >= 1"):
        copy_arrival(model, 0)
    with pytest.raises(ScenarioError, match="copy_attempts"):
        load_scenario("three-node", {"copy_attempts": "0"})
    # enough attempts make the lossy run the run over the link's noise alone (every copy heralded)
    sets = {"t_end": "2", "link": "snspd-ull", "fiber_km": "100"}
    many = run_inproc(load_scenario("three-node", {**sets, "copy_attempts": "100000"}), "qsdc")
    one = run_inproc(load_scenario("three-node", sets), "qsdc")
    noise_only = run_inproc(load_scenario("three-node", {**sets, "fiber_km": "0", "copy_attempts": "100000"}), "qsdc")
    assert many.metrics["final_phase_error"] == pytest.approx(noise_only.metrics["final_phase_error"], rel=1e-3)
    assert one.metrics["final_phase_error"] != pytest.approx(many.metrics["final_phase_error"], rel=1e-3)


def test_a_scenario_files_fiber_table_gives_each_link_its_length(tmp_path):
    from qsdc_ros.link.scenario_links import incoming_arrivals
    from qsdc_ros.scenario.loader import SCENARIO_DIR

    text = (SCENARIO_DIR / "three-node.yaml").read_text()
    path = tmp_path / "fibers.yaml"
    path.write_text(text + '\nfiber_km: {"1-2": 50 km, "3-2": 120}\n')
    scenario = load_scenario(str(path), {"link": "gys", "fiber_km": "10"})
    assert scenario.link_lengths == {(1, 2): 50.0, (2, 3): 120.0}
    got = incoming_arrivals(scenario.settings, 2, (1, 3), scenario.link_lengths)
    for source, km in ((1, 50.0), (3, 120.0)):
        assert got[source] == copy_arrival(link_model(_over("gys", km), source, 2))
    assert incoming_arrivals(scenario.settings, 3, (1,), scenario.link_lengths)[1] == \
        copy_arrival(link_model(_over("gys", 10.0), 1, 3))  # not in the table: the setting
    for table, text in (('{"1-9": 5}', "fiber_km.1-9.*no communication link"), ('{"12": 5}', "written 'i-j'"),
                        ('{"1-2": -3}', "fiber_km.1-2.*must lie in")):
        path.write_text((SCENARIO_DIR / "three-node.yaml").read_text() + f"\nfiber_km: {table}\n")
        with pytest.raises(ScenarioError, match=text):
            load_scenario(str(path))


def test_qsdc_link_prints_the_table_writes_json_and_refuses_bad_arguments_in_one_line(tmp_path, capsys):
    import json

    from qsdc_ros.cli import main

    assert main(["link", "--profiles", "gys", "--distances", "0,100,150", "--json", str(tmp_path / "l.json")]) == 0
    out = capsys.readouterr().out
    assert "longest fiber with a key: gys 142.2 km" in out
    rows = json.loads((tmp_path / "l.json").read_text())["rows"]
    assert [r["length_km"] for r in rows] == [0, 100, 150] and rows[2]["asymptotic_bps"] == 0
    for argv, text in ((["--profiles", "nope"], "unknown profile 'nope'"), (["--distances", "a"], "--distances"),
                       (["--reach", "three-node"], "a phase scenario")):
        assert main(["link", *argv]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("qsdc link: error:") and text in err and "\n" not in err


@pytest.mark.parametrize("argv, line", [
    (["--distances", "nan"], "argument --distances: expected a number >= 0 and <= 10000, got 'nan'"),
    (["--distances", "1,inf"], "argument --distances: expected a number >= 0 and <= 10000, got 'inf' in '1,inf'"),
    (["--distances=-1e3"], "argument --distances: expected a number >= 0 and <= 10000, got '-1e3'"),
    (["--distances", "2e4"], "argument --distances: expected a number >= 0 and <= 10000, got '2e4'"),
    (["--distances", ","], "argument --distances: expected numbers separated by commas, got ','"),
    (["--consumption", "--distances", "nan"], "argument --distances: expected a number >= 0 and <= 10000, got 'nan'"),
    (["--reach", "ac-step-load", "--distances", "inf"],
     "argument --distances: expected a number >= 0 and <= 10000, got 'inf'"),
    (["--reach", "ac-step-load", "--attempts-list", "1,0"],
     "argument --attempts-list: expected a whole number from 1 to 1000000000 or auto, got '0' in '1,0'"),
    (["--reach", "ac-step-load", "--attempts-list", "inf"],
     "argument --attempts-list: expected a whole number from 1 to 1000000000 or auto, got 'inf'"),
    (["--attempts", "2000000000"], "argument --attempts: expected a whole number from 1 to 1000000000 or auto, got "
                                   "'2000000000'"),
    (["--attempts", "automatic"], "argument --attempts: expected a whole number from 1 to 1000000000 or auto, got "
                                  "'automatic'"),
    (["--reach", "ac-step-load", "--attempts-list", ","],
     "argument --attempts-list: expected attempt counts separated by commas, got ','"),
    (["--shots", "10000000000000000000"], "argument --shots: expected a whole number from 0 to 1000000000000000000, "
                                          "got '10000000000000000000'"),
])
def test_qsdc_link_refuses_a_number_out_of_range_in_one_line(argv, line, capsys):
    from qsdc_ros.cli import main

    assert main(["link", *argv]) == 2
    assert capsys.readouterr().err == f"qsdc link: error: {line} (see qsdc link --help)\n"


def _cigre_mv() -> str:
    from qsdc_ros.scenario.loader import SCENARIO_DIR

    return str(SCENARIO_DIR / "cigre-mv.yaml")


@pytest.mark.parametrize("name, sets, notes", [
    ("three-node", {"fiber_km": "50"},
     ["--set: key 'fiber_km': has no effect with link=ideal: it loses nothing at any length"]),
    ("three-node", {"copy_attempts": "5"}, ["--set: key 'copy_attempts': has no effect with link=ideal and "
                                            "key_mode=stream: every copy arrives at its first attempt"]),
    ("three-node", {"fiber_km": "0", "copy_attempts": "1"}, []),  # the defaults
    ("three-node", {"link": "gys", "fiber_km": "50", "copy_attempts": "5"}, []),
    ("cigre-mv", {}, []),  # its fiber_km table is the grid's data: it takes effect with a lossy profile
    ("cigre-mv", {"link": "gys", "fiber_km": "5"},
     [f"--set: key 'fiber_km': has no effect: the fiber_km table of {_cigre_mv()} gives every link its length"]),
    ("cigre-mv", {"link": "gys"}, []),
])
def test_a_link_setting_without_effect_is_one_warning_line(name, sets, notes):
    import warnings

    from qsdc_ros.scenario.loader import SettingWithoutEffect

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scenario = load_scenario(name, sets)
    assert scenario.notes == notes
    assert [str(w.message) for w in caught if w.category is SettingWithoutEffect] == notes


def test_a_scenario_files_setting_without_effect_names_its_key(tmp_path):
    from qsdc_ros.scenario.loader import SCENARIO_DIR

    path = tmp_path / "s.yaml"
    text = (SCENARIO_DIR / "three-node.yaml").read_text()
    path.write_text(text.replace("settings:\n", "settings:\n  copy_attempts: 3\n", 1))
    assert load_scenario(str(path)).notes == [f"{path}: key 'settings.copy_attempts': has no effect with link=ideal "
                                              f"and key_mode=stream: every copy arrives at its first attempt"]


def test_qsdc_run_plan_and_sweep_warn_once_and_the_run_keeps_the_note(tmp_path, capsys):
    import json

    from qsdc_ros.cli import main

    note = "--set: key 'fiber_km': has no effect with link=ideal: it loses nothing at any length"
    assert main(["plan", "three-node", "--set", "fiber_km=50"]) == 0
    assert capsys.readouterr().err == f"qsdc: warning: {note}\n"
    out = tmp_path / "run"
    assert main(["run", "three-node", "--set", "fiber_km=50", "--set", "t_end=1", "-q", "--out", str(out)]) == 0
    assert capsys.readouterr().err == f"qsdc: warning: {note}\n"
    assert json.loads((out / "summary.json").read_text())["warnings"] == [note]
    assert main(["sweep", "phase-ring", "--sizes", "3,4", "--set", "fiber_km=50", "--set", "t_end=1", "-q",
                 "--out", str(tmp_path / "sweep")]) == 0
    assert capsys.readouterr().err == f"qsdc: warning: {note}\n"  # loaded for each size and each run: said once
