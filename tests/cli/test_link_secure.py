"""``qsdc link --reach SCENARIO --secure``: its one-line errors, and its outputs with the runs stood in for."""

import json
import re

import pytest

from qsdc_ros.cli import main
from qsdc_ros.engine import secure_reach
from qsdc_ros.engine.link_reach import ReachRow


@pytest.mark.parametrize("argv, words", [
    (["link", "--secure"], "--secure: give the scenario with --reach SCENARIO"),
    (["link", "--reach", "ac-step-load", "--secure", "--controller", "qsdc"], "--secure: qsdc keys no link"),
    (["link", "--reach", "ac-step-load", "--secure", "--controller", "nope"], "runs qsdc, qsdc-keyed"),
    (["link", "--reach", "ac-step-load", "--secure", "--attempts", "10"], "the runs take copy_attempts=auto"),
    (["link", "--reach", "ac-step-load", "--secure", "--attempts-list", "1,auto"], "drop --attempts"),
    (["link", "--reach", "ac-step-load", "--secure", "--set", "eps_sec=1e-12"], "give eps_cor only"),
    (["link", "--reach", "three-node-phase", "--secure"], "unknown scenario"),
    (["link", "--reach", "three-node", "--secure"], "a phase scenario"),
    (["link", "--reach", "cigre-mv", "--secure"], "gives its links their own lengths (its fiber_km table)"),
    (["link", "--reach", "ac-step-load", "--secure", "--profiles", "nope"], "--profiles: unknown profile 'nope'"),
])
def test_errors_exit_2_with_one_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert re.match(r"qsdc( \w+)?: error:", err) and words in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("option, value, words", [
    ("--epsilon-per-hour", "1", "argument --epsilon-per-hour: expected a number > 0 and < 1, got '1'"),
    ("--max-km", "0", "argument --max-km: expected a number <= 10000 and > 0, got '0'"),
    ("--supply", "lazy", "argument --supply: invalid choice: 'lazy'"),
])
def test_bad_numbers_are_one_line(option, value, words, capsys):
    assert main(["link", "--reach", "ac-step-load", "--secure", option, value]) == 2
    err = capsys.readouterr().err
    assert err.startswith("qsdc link: error: ") and words in err and len(err.strip().splitlines()) == 1


def test_the_command_prints_the_table_and_writes_json_and_plot(tmp_path, monkeypatch, capsys):
    seen = []

    def row(scenario, controller, profile, km, shots, attempts, overrides):
        seen.append((controller, attempts, overrides["key_mode"], float(overrides["eps_sec"])))
        met = km <= 100.0
        return ReachRow(profile, km, shots, attempts, 1e-6, 1e-4 if met else 0.1, [1.0], 0, met, 0.0, [1, 1])
    monkeypatch.setattr(secure_reach, "reach_row", row)
    out = tmp_path / "out"
    assert main(["link", "--reach", "ac-step-load", "--secure", "--profiles", "snspd-ull", "--out", str(out),
                 "--json", str(tmp_path / "s.json"), "--quiet", "--supply", "on-demand"]) == 0
    printed = capsys.readouterr().out
    assert "| snspd-ull |" in printed and "bound by criteria" in printed
    data = json.loads((tmp_path / "s.json").read_text())
    (entry,) = data["secure_reach"]
    assert entry["binding"] == "criteria" and 99.0 <= entry["km"] <= 100.0 and data["supply"] == "on-demand"
    assert {c for c, *_ in seen} == {"qsdc-keyed"} and {(a, k) for _, a, k, _ in seen} == {("auto", "otp")}
    assert {e for *_, e in seen} <= {10.0 ** -k for k in range(9, 16)}
    assert (out / "secure_reach.png").exists() and (out / "secure_reach.md").exists()
