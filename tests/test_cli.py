"""The qsdc command line: outputs, listing, help and exit statuses."""

import csv
import json
import subprocess
import sys

import pytest

from qsdc_ros.cli import main


def test_run_writes_summary_trajectories_and_plots(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "three-node", "--controller", "qdc", "--seed", "4", "--out", str(out),
                 "--set", "t_end=2"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    for key in ("scenario", "engine", "controller", "seed", "dt", "t_end", "metrics"):
        assert key in summary
    assert (summary["scenario"], summary["engine"], summary["controller"], summary["seed"]) == \
        ("three-node", "inproc", "qdc", 4)
    assert summary["t_end"] == 2.0 and summary["dt"] == 0.01
    assert {"final_phase_error", "final_phase_spread"} <= set(summary["metrics"])
    with open(out / "trajectories.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t", "phi_1", "phi_2", "phi_3"]
    assert len(rows) == 1 + 201 and float(rows[-1][0]) == pytest.approx(2.0)
    assert (out / "phases.png").stat().st_size > 10_000 and (out / "bloch.png").is_file()
    printed = capsys.readouterr().out
    assert str(out) in printed and "final_phase_error" in printed


def test_eve_run_reports_both_attackers(tmp_path):
    out = tmp_path / "eve"
    assert main(["run", "eve-single-qubit", "--out", str(out), "--set", "trials=20"]) == 0
    m = json.loads((out / "summary.json").read_text())["metrics"]
    for family in ("equator", "random_theta"):
        assert {"x", "y", "z", "paper_phi", "paper_error", "two_axis_phi", "two_axis_error"} <= set(m[family])
    assert (out / "eve.png").is_file()


def test_scenarios_lists_one_line_each(capsys):
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert {ln.split()[0] for ln in lines} >= {"three-node", "two-node-mixed", "eve-single-qubit"}


@pytest.mark.parametrize("argv,words", [
    (["run", "no-such"], "unknown scenario"),
    (["run", "three-node", "--set", "dt=0.5"], "K*dt <= 1"),
    (["run", "three-node", "--set", "dt=fast"], "settings" if False else "dt"),
])
def test_errors_exit_2_with_one_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("qsdc: error:") and words in err and "Traceback" not in err


def test_help_of_every_subcommand():
    for argv in (["--help"], ["run", "--help"], ["scenarios", "--help"], ["bench", "--help"]):
        proc = subprocess.run([sys.executable, "-m", "qsdc_ros.cli", *argv], capture_output=True, text=True)
        assert proc.returncode == 0 and "usage: qsdc" in proc.stdout
