"""Property-based fuzzing of the input files and options: bad input gives one line naming the culprit, never a
traceback.

One test per surface, each at least 2 000 seeded cases (fuzz_contract.py): scenario files, parameter files,
``--set`` values, plan files (checked against their scenario as ``qsdc run --plan`` does), keystores and the
command line. The cases are the built-in files with keys replaced (by wrong types, units, signs, NaN and
infinities, lists for scalars, garbage), deleted, added or wrapped, and their bytes overwritten or cut. Each case
either loads or raises the surface's error (ScenarioError; PlanError for plans; UsageError for the command
line), one line that starts with the file or option and names a key the file has. Loaded cases must make sense:
1 to MAX_STEPS steps, finite settings, keys of at least 16 bytes. The known defects of issue 17 have tests of
their own at the end, which check the error text.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import subprocess
import sys

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from qsdc_ros.cli import UsageError, build_parser, main
from qsdc_ros.plan import PlanError, build_plan, check_plan, load_plan
from qsdc_ros.scenario import ScenarioError, load_scenario
from qsdc_ros.scenario.loader import KINDS, SCENARIO_DIR
from qsdc_ros.schema.params import PARAMS_DIR
from qsdc_ros.schema.settings import MAX_STEPS, RunSettings
from qsdc_ros.security.keystore import Keystore

from fuzz_contract import (
    CASES,
    FUZZ,
    Documents,
    Tally,
    assert_names_the_culprit,
    assert_one_line,
    broken,
    damage,
    damages,
    dump,
)
from timing import deadline

BUILTIN = {p.stem: yaml.safe_load(p.read_text()) for p in sorted(SCENARIO_DIR.glob("*.yaml"))}
PARAMS = {p.stem: yaml.safe_load(p.read_text()) for p in sorted(PARAMS_DIR.glob("*.yaml"))}
#: every file a case may name in its error besides the ones it writes: the built-in scenarios and parameter files
BUILTIN_DOCS = {**{str(SCENARIO_DIR / f"{n}.yaml"): d for n, d in BUILTIN.items()},
                **{str(PARAMS_DIR / f"{n}.yaml"): d for n, d in PARAMS.items()}}

def documents(*written) -> Documents:
    """The files a case wrote, ``(path, bytes, document or None)``, and the built-ins: where its error may point."""
    return Documents(BUILTIN_DOCS, {str(path): (data, doc) for path, data, doc in written})


def assert_sensible(sc) -> None:
    """What a loaded scenario promises: finite settings, and 1 to MAX_STEPS steps if it is time-stepped."""
    for value in dataclasses.asdict(sc.settings).values():
        assert not isinstance(value, float) or math.isfinite(value)
    if isinstance(sc.settings, RunSettings):
        assert 1 <= sc.n_steps <= MAX_STEPS


@pytest.mark.slow  # 2 000 cases: the full suite (CI) runs it, --fast leaves it out
# --- scenario files --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("surface", ["scenario", "parameters"])
def test_a_broken_scenario_or_parameter_file_gives_one_line_naming_file_and_key(scratch, surface):
    tally = Tally()
    # both parameter files, the AC one also as a ring's template (the other grid scenarios add only events)
    grid = ["ac-step-load", "ac-ring", "dc-microgrid"]

    params = scratch / "p.yaml"
    # the scenarios of the parameter files' cases: a grid scenario that names p.yaml, written once
    grid_scenarios = {n: (scratch / f"{n}.yaml", {**BUILTIN[n], "parameters": params.name}) for n in grid}
    for path, doc in grid_scenarios.values():
        path.write_bytes(dump(doc))

    @FUZZ
    @given(name=st.sampled_from(grid if surface == "parameters" else sorted(BUILTIN)), how=damages)
    def case(name, how):
        if surface == "parameters":
            data, doc = broken(PARAMS[BUILTIN[name]["parameters"]], how)
            params.write_bytes(data)
            scenario, scenario_doc = grid_scenarios[name]
            written = [(params, data, doc), (scenario, b"", scenario_doc)]
        else:
            data, doc = broken(BUILTIN[name], how)
            scenario = scratch / "s.yaml"
            scenario.write_bytes(data)
            written = [(scenario, data, doc)]
        try:
            assert_sensible(load_scenario(str(scenario)))
            tally["loaded"] += 1
        except ScenarioError as exc:
            assert_names_the_culprit(exc, documents(*written))
            tally["error"] += 1
            tally["file-level" if not exc.key else "key"] += 1

    case()
    assert tally.cases >= CASES, tally
    assert tally["loaded"] >= 50 and tally["key"] >= 500 and tally["file-level"] >= 50, tally


# --- --set values ----------------------------------------------------------------------------------------------
SETTING_NAMES = sorted({n for k in KINDS.values() for n in k.settings.names()})
SET_VALUES = ["0", "1", "-1", "3", "7", "0.004", "0.006", "1e-300", "1e300", "1e400", "nan", "inf", "-inf", "5 ms",
              "10 s", "1 min", "2 parsecs", "", " ", "+7", "--5", "٣", "²", "1_0", "9" * 30, "0.5", "1.5", "exact",
              "first-order", "bb84", "pre-shared", "qkd", "30 deg", "10 %", "a\nb", "\x00", "2", "0.02", "20 ms",
              "4096", "100000000000000000000", "-0", "0.1", "1 kW"]
#: a --set item: KEY=VALUE from the pools, or a malformed one; up to three per case (None: fewer)
assignment = st.tuples(st.sampled_from([*SETTING_NAMES, "", "typo", " dt"]), st.sampled_from(SET_VALUES)).map(
    lambda kv: f"{kv[0]}={kv[1]}") | st.sampled_from(["t_end", "=3", "==", "dt=="])
assignments = st.tuples(assignment, st.none() | assignment, st.none() | assignment).map(
    lambda items: [i for i in items if i is not None])


@pytest.mark.slow  # 2 000 cases: the full suite (CI) runs it, --fast leaves it out
def test_set_values_load_with_1_to_max_steps_or_give_one_line_naming_the_setting():
    from qsdc_ros.scenario.loader import parse_assignments

    tally = Tally()
    # every kind's settings, and its size setting; one grid file (the settings do not depend on the parameters)
    names = ["three-node", "two-node-mixed", "phase-ring", "eve-single-qubit", "ac-ring"]

    @FUZZ
    @given(name=st.sampled_from(names), items=assignments)
    def case(name, items):
        try:
            overrides = parse_assignments(items)
            sc = load_scenario(name, overrides)
        except ScenarioError as exc:
            assert_names_the_culprit(exc, {"--set": None, **BUILTIN_DOCS})
            if exc.source == "--set":
                assert exc.key == "" or exc.key in overrides, (exc.key, items)
                tally["--set error"] += 1
            else:  # the file's own dt or t_end, against a --set one
                assert exc.key in ("settings.t_end", "settings.dt"), str(exc)
                tally["file error"] += 1
            return
        assert_sensible(sc)
        for key in overrides:
            assert key in sc.overrides
        tally["loaded"] += 1

    case()
    assert tally.cases >= CASES, tally
    assert tally["loaded"] >= 50 and tally["--set error"] >= 500, tally


# --- plan files --------------------------------------------------------------------------------------------------
def _base_plans(tmp_path) -> list[dict]:
    """Plans of every shape: default, several hosts with a keystore and a forger, intercept-resend with composed
    DERs, BB84 link keys with a composed lockstep (the two-DER scenario where it can: each case parses its plan)."""
    keys = tmp_path / "keys.yaml"
    Keystore.generate([(1, 2), (2, 3), (1, 3)]).save(keys)
    plans = [build_plan("two-node-mixed", run_id="a1"),
             build_plan("three-node", "qsdc-keyed", {"t_end": "1"}, keystore=str(keys), attack="forge:1>2:0.3",
                        hosts=["A=plant,recorder", "B=der1-3"], domain_id=7, run_id="b2"),
             build_plan("two-node-mixed", "qdc", ders_per_process=2, intercept_resend=True, run_id="c3"),
             build_plan("two-node-mixed", "qsdc-keyed", {"t_end": "1", "link_keys": "bb84", "bb84_qubits": "4096"},
                        compose=["lockstep=plant,der1-2"], run_id="d4")]
    return [p.to_dict() for p in plans]


@pytest.mark.slow  # 2 000 cases: the full suite (CI) runs it, --fast leaves it out
def test_a_broken_plan_file_gives_one_line_naming_file_and_key_before_any_process_starts(scratch):
    tally = Tally()
    bases = _base_plans(scratch)

    @FUZZ
    @given(base=st.sampled_from(range(len(bases))), how=damages)
    def case(base, how):
        path = scratch / "plan.yaml"
        data, doc = broken(bases[base], how)
        path.write_bytes(data)
        try:
            plan = load_plan(path)
            check_plan(plan)
            tally["loaded"] += 1
        except PlanError as exc:
            assert_names_the_culprit(exc, documents((path, data, doc)))
            assert exc.source == str(path)
            tally["error"] += 1
            if exc.key in ("scenario", "controller", "nodes", "keystore") or exc.key.startswith(("settings.",
                                                                                                   "topics.")):
                tally["against the scenario"] += 1

    case()
    assert tally.cases >= CASES, tally
    assert tally["loaded"] >= 50 and tally["error"] >= 500 and tally["against the scenario"] >= 20, tally


@pytest.mark.slow  # 2 000 cases: the full suite (CI) runs it, --fast leaves it out
# --- keystores ---------------------------------------------------------------------------------------------------
def test_a_broken_keystore_gives_one_line_naming_file_and_link(scratch):
    tally = Tally()
    good = scratch / "good.yaml"
    Keystore.generate([(1, 2), (2, 3)]).save(good)
    base = yaml.safe_load(good.read_text())

    @FUZZ
    @given(how=damages)
    def case(how):
        path = scratch / "keys.yaml"
        data, doc = (damage(good.read_bytes(), *how[1]), None) if how[0] == "bytes" else broken(base, how)
        path.write_bytes(data)
        try:
            keystore = Keystore.load(path)
        except ScenarioError as exc:
            assert_names_the_culprit(exc, documents((path, data, doc)))
            tally["error"] += 1
            return
        assert keystore.keys and all(len(k) >= 16 and i >= 0 and j >= 0 for (i, j), k in keystore.keys.items())
        tally["loaded"] += 1

    case()
    assert tally.cases >= CASES, tally
    assert tally["loaded"] >= 50 and tally["error"] >= 500, tally


# --- the command line --------------------------------------------------------------------------------------------
COMMANDS = {
    "run": ["--plan", "--controller", "--seed", "--out", "--set", "--engine", "--ders-per-process", "--timeout",
            "--startup-timeout", "--fraction", "--attacker", "--executor", "--foxglove", "-q", "--realtime"],
    "plan": ["--controller", "--seed", "--set", "--domain-id", "--host", "--discovery", "--ders-per-process"],
    "attack": ["--copies", "--window", "--seed", "--links", "--inproc", "--controller"],
    "detect": ["--fractions", "--noise", "--dt", "--trials", "--hours", "--pairs", "--seed"],
    "replay": ["--rate", "--topics", "-q"],
    "bench": ["--t-end", "--microgrids", "--ders-per-process", "--delay", "--loss", "--ros", "--json"],
    "intercept": ["--fraction", "--attacker", "--seed", "--links", "--controller"],
    "layout": ["--bloch-der", "--out"],
    "der": ["--der-id", "--plan", "--node", "--scenario", "--set"],
    "host": ["--plan", "--name", "-q"],
}
positionals = {"run": "three-node", "plan": "three-node", "attack": "b", "replay": "b", "bench": "grid",
               "intercept": "three-node", "layout": "three-node", "detect": None, "der": None, "host": None}
ARG_VALUES = ["0", "1", "-1", "3", "101", "102", "0.5", "1.5", "nan", "inf", "-inf", "1e309", "", "x", "qsdc", "events",
              "measure", "ros", "grid", "1>2", "t_end=1", "--", "-q", "\n", "\x1f", "0x10", "1e3", "٣", "2.0", "+1",
              " 4", "1000000000000000000000"]
#: up to four options of the command, each with a value (None: fewer)
options = st.tuples(*[st.none() | st.tuples(st.sampled_from(range(100)), st.sampled_from(ARG_VALUES))] * 4).map(
    lambda items: [i for i in items if i is not None])


def _bounds_hold(args) -> bool:
    """Every number the parser accepted lies within what its option says."""
    checks = {"seed": lambda v: v >= 0, "ders_per_process": lambda v: v >= 1, "timeout": lambda v: v > 0,
              "startup_timeout": lambda v: v > 0, "fraction": lambda v: 0 < v <= 1, "copies": lambda v: v >= 1,
              "window": lambda v: v >= 1, "noise": lambda v: 0 <= v < 1, "trials": lambda v: v >= 1,
              "hours": lambda v: v > 0, "pairs": lambda v: v >= 1, "rate": lambda v: v >= 0,
              "t_end": lambda v: v > 0, "microgrids": lambda v: v >= 3, "delay": lambda v: v >= 0,
              "loss": lambda v: 0 <= v <= 1, "domain_id": lambda v: 0 <= v <= 101, "bloch_der": lambda v: v >= 1,
              "der_id": lambda v: v >= 1}
    return all(check(getattr(args, name)) for name, check in checks.items()
               if isinstance(getattr(args, name, None), (int, float)) and not isinstance(getattr(args, name), bool)
               and getattr(args, name) is not None and math.isfinite(getattr(args, name)))


@pytest.mark.slow  # 2 000 cases: the full suite (CI) runs it, --fast leaves it out
def test_a_bad_command_line_is_one_line_naming_the_argument():
    tally = Tally()
    parser = build_parser()

    @FUZZ
    @given(command=st.sampled_from(sorted(COMMANDS)), options=options, junk_word=st.booleans())
    def case(command, options, junk_word):
        argv = [command] + ([positionals[command]] if positionals[command] else [])
        for k, value in options:
            argv += [COMMANDS[command][k % len(COMMANDS[command])], value]
        if junk_word:
            argv.append("--no-such-option")
        try:
            args = parser.parse_args(argv)
        except UsageError as exc:
            text = str(exc)
            assert_one_line(text)
            assert text.startswith((f"qsdc {command}: error: argument ", f"qsdc {command}: error: the following",
                                    "qsdc: error: unrecognized arguments: ")), text
            tally["refused"] += 1
            return
        assert _bounds_hold(args), argv
        tally["parsed"] += 1

    case()
    assert tally.cases >= CASES, tally
    assert tally["parsed"] >= 200 and tally["refused"] >= 500, tally


# --- the known defects of issue 17, each with its error text -------------------------------------------------------
def _scenario(tmp_path, edit, name="three-node") -> str:
    doc = copy.deepcopy(BUILTIN[name])
    edit(doc)
    path = tmp_path / "s.yaml"
    path.write_bytes(dump(doc))
    return str(path)


@pytest.mark.parametrize("edit, words", [
    (lambda d: d.update(controllers=5), "key 'controllers': expected a list of controller names"),
    (lambda d: d.update(controllers="qsdc"), "key 'controllers': expected a list of controller names, e.g. [qsdc, "
                                             "qdc], got 'qsdc'"),
    (lambda d: d.update(controllers=[]), "key 'controllers': expected a list of controller names"),
    (lambda d: d.update(target_phas="1 rad"), "key 'target_phas': unknown key"),
    (lambda d: d["settings"].update(t_end="1e400 s"), "key 'settings.t_end': must be a finite number"),
    (lambda d: d["settings"].update(seed=-1), "key 'settings.seed': must be >= 0, got -1"),
    (lambda d: d["events"].append({"type": "mixing", "at": "1 s", "ders": [1], "purity": math.nan}),
     "key 'events[0].purity': must be a finite number"),
])
def test_the_known_scenario_defects_give_their_line(tmp_path, edit, words):
    path = _scenario(tmp_path, edit)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value).startswith(f"{path}: {words}"), str(info.value)


def test_a_scenario_or_plan_file_that_is_not_utf8_is_one_line(tmp_path):
    for load, what, where in ((load_scenario, "scenario file", "file: "), (load_plan, "plan", "")):
        path = tmp_path / "binary.yaml"
        path.write_bytes(b"name: x\xff\xfe\n")
        with pytest.raises(ScenarioError) as info:  # PlanError is one
            load(str(path))
        assert str(info.value) == f"{path}: {where}not UTF-8 text (byte 7 is 0xff); a {what} is YAML text"
        path.write_text("a: [\n")
        with pytest.raises(ScenarioError) as info:
            load(str(path))
        assert str(info.value) == f"{path}: {where}not valid YAML: while parsing a flow node, did not find expected " \
                                  f"node content at line 2, column 1"
        (tmp_path / "folder.yaml").mkdir(exist_ok=True)
        with pytest.raises(ScenarioError, match=f"folder.yaml: {where}cannot read the {what}: it is a directory"):
            load(str(tmp_path / "folder.yaml"))


@pytest.mark.parametrize("sets, words", [
    ({"t_end": "0.004"}, "--set: key 't_end': t_end / dt = 0.004 s / 0.01 s = 0.4 rounds to 0 steps; a run needs at "
                         "least 1"),
    ({"dt": "1e-300"}, "--set: key 'dt': t_end / dt = 10 s / 1e-300 s = 1e+301 steps; a run has at most 1e+07 steps"),
    ({"t_end": "1e308", "dt": "1e-10"}, "--set: key 't_end': t_end / dt = 1e+308 s / 1e-10 s = inf steps"),
    ({"dt": "0"}, "--set: key 'dt': must be > 0 s, got 0 s"),
    ({"shots": "99999999999999999999999"}, "--set: key 'shots': must be <= 1000000000000000000"),
    ({"bb84_qubits": "0"}, "--set: key 'bb84_qubits': must be >= 1, got 0"),
    ({"seed": "--5"}, "--set: key 'seed': expected a whole number, got '--5'"),
    ({"seed": str(2 ** 63)}, "--set: key 'seed': must be <= 9223372036854775807, got 9223372036854775808"),
    ({"key_seed": str(-2 ** 63 - 1)}, "--set: key 'key_seed': must be >= -9223372036854775808, got "
                                      "-9223372036854775809"),
])
def test_set_values_out_of_range_name_the_setting(sets, words):
    with pytest.raises(ScenarioError) as info:
        load_scenario("three-node", sets)
    assert str(info.value).startswith(words), str(info.value)


def test_a_ring_beyond_the_der_limit_is_refused_naming_its_size():
    from qsdc_ros.scenario.loader import MAX_DERS

    with pytest.raises(ScenarioError) as info:
        load_scenario("ac-ring", {"microgrids": str(MAX_DERS // 3 + 1)})
    assert str(info.value) == f"--set: key 'microgrids': {3 * (MAX_DERS // 3 + 1)} DERs; a scenario has at most " \
                              f"{MAX_DERS}"
    with pytest.raises(ScenarioError, match="'nodes': must be <= 10000"):
        load_scenario("phase-ring", {"nodes": "10001"})


def test_a_phase_ring_whose_template_is_itself_is_refused(tmp_path):
    path = _scenario(tmp_path, lambda d: d.update(template=str(tmp_path / "s.yaml")), "phase-ring")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value) == f"{path}: key 'template': {path} is a 'phase-ring' scenario; the template must be a " \
                              f"phase one"


def test_a_grid_without_a_steady_state_is_a_scenario_error(tmp_path):
    from qsdc_ros.engine.factory import build_plant

    params = copy.deepcopy(PARAMS["ac-networked-microgrid"])
    for load in params["loads"]:
        load["power"] = "100 MW"
    (tmp_path / "p.yaml").write_bytes(dump(params))
    path = _scenario(tmp_path, lambda d: d.update(parameters="p.yaml"), "ac-step-load")
    with pytest.raises(ScenarioError, match=r"p\.yaml: file: no droop equilibrium"):
        build_plant(load_scenario(path), "qsdc")


@pytest.mark.parametrize("edit, key, words", [
    (lambda d: d.update(scenario="nope"), "scenario", "nope: file: unknown scenario"),
    (lambda d: d["settings"].update(t_end="0.001"), "settings.t_end", "rounds to 0 steps"),
    (lambda d: d["settings"].update(dt="fast"), "settings.dt", "expected a time like '1 s', got 'fast'"),
    (lambda d: d.update(controller="dapi"), "controller", "controller 'dapi' does not apply to three-node"),
    (lambda d: d["nodes"]["der3"].update(der_id=4), "nodes",
     "the DER nodes must be those of three-node, DERs 1-3; none for 3; 4 not in it"),
    (lambda d: d.update(keystore="missing-keys.yaml"), "keystore", "missing-keys.yaml: file: cannot read the keystore"),
    (lambda d: d["lockstep"].update(timeout=math.nan), "lockstep.timeout", "expected a positive number of seconds"),
])
def test_a_plan_broken_against_its_scenario_names_the_key(tmp_path, edit, key, words):
    data = build_plan("three-node", run_id="e5").to_dict()
    edit(data)
    path = tmp_path / "plan.yaml"
    path.write_bytes(dump(data))
    with pytest.raises(PlanError) as info:
        check_plan(load_plan(path))
    assert info.value.key == key and str(info.value).startswith(f"{path}: key '{key}': ") and words in str(info.value)
    assert_one_line(str(info.value))


def test_the_cli_refuses_a_broken_plan_before_it_starts_a_process(tmp_path, capsys):
    data = build_plan("three-node", run_id="f6").to_dict()
    data["settings"]["t_end"] = "0.004"
    path = tmp_path / "plan.yaml"
    path.write_bytes(dump(data))
    for argv in (["run", "--plan", str(path), "--out", str(tmp_path / "out")],
                 ["host", "--plan", str(path), "--name", "local", "--out", str(tmp_path / "out")]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err == f"qsdc: error: {path}: key 'settings.t_end': t_end / dt = 0.004 s / 0.01 s = 0.4 rounds to 0 " \
                      f"steps; a run needs at least 1 (t_end >= dt / 2)\n"
    assert not (tmp_path / "out").exists()  # no process started, nothing written


@pytest.mark.parametrize("argv, words", [
    (["run", "three-node", "--set", "t_end=0.004"], "qsdc: error: --set: key 't_end': t_end / dt"),
    (["run", "bin.yaml"], "file: not UTF-8 text"),
    (["run", "three-node", "--seed", "-3"], "qsdc run: error: argument --seed: expected a whole number from 0 to "
                                            "9223372036854775807, got '-3' (see qsdc run --help)"),
    (["detect", "--trials", "0"], "qsdc detect: error: argument --trials: expected a whole number >= 1, got '0'"),
    (["run", "three-node", "--timeout", "nan"], "argument --timeout: expected a number > 0, got 'nan'"),
    (["run", "three-node", "--bogus"], "qsdc: error: unrecognized arguments: --bogus (see qsdc --help)"),
    (["plan", "three-node", "--keystore", "nowhere.yaml"], "qsdc: error: --keystore: nowhere.yaml: file: cannot read "
                                                           "the keystore: no such file"),
    (["keystore", "eve-single-qubit", "--out", "k.yaml"], "qsdc: error: eve-single-qubit has no communication graph"),
    (["plan", "three-node", "--out", "."], "qsdc: error: .: Is a directory"),
    (["sweep", "phase-ring", "--sizes", "3,2"], "qsdc: error: --sizes: 2: a ring needs at least 3 members, got 2"),
])
def test_the_cli_exits_2_with_one_line_on_stderr(tmp_path, argv, words):
    (tmp_path / "bin.yaml").write_bytes(b"\xff\xfe")
    proc = subprocess.run([sys.executable, "-m", "qsdc_ros.cli", *argv], capture_output=True, text=True,
                          cwd=tmp_path, timeout=deadline(120))
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and words in proc.stderr, proc.stderr


def test_intercept_of_a_scenario_whose_first_controller_is_classical_exits_2(tmp_path, capsys):
    path = _scenario(tmp_path, lambda d: d.update(controllers=["dapi", "qsdc"]), "ac-step-load")
    assert main(["intercept", path]) == 2  # it raised SystemExit with status 1
    assert capsys.readouterr().err == "qsdc: error: intercept-resend needs a quantum controller, not dapi\n"


@pytest.mark.ros
@pytest.mark.parametrize("argv, line", [
    (["der", "--ros-args", "--bogus"], "qsdc der: error: --ros-args: unknown arguments ['--bogus']"),
    (["der", "--ros-args", "-p", "der_id:=abc", "-p", "scenario:=three-node"],
     "qsdc der: error: --ros-args: Trying to set parameter 'der_id' to 'abc' of type 'STRING', expecting type "
     "'INTEGER': der_id"),
])
def test_ros_arguments_rclpy_refuses_exit_2_with_one_line(argv, line):
    proc = subprocess.run([sys.executable, "-m", "qsdc_ros.cli", *argv], capture_output=True, text=True,
                          timeout=deadline(120))
    assert proc.returncode == 2 and proc.stderr == line + "\n", proc.stderr
