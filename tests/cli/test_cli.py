"""The qsdc command line: outputs, listing, help and exit statuses."""

import csv
import json
import math
import re
import subprocess
import sys

import pytest

from qsdc_ros.cli import main

from timing import deadline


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
    assert "\nsecurity: none (φ readable from the twin copies" in printed and summary["security"]["regime"] == "none"


def test_run_prints_the_certificate_of_a_one_time_pad_run(tmp_path, capsys):
    out = tmp_path / "otp"
    assert main(["run", "three-node", "--controller", "qsdc-keyed", "--set", "key_mode=otp", "--set", "t_end=0.5",
                 "--out", str(out), "-q"]) == 0
    security = json.loads((out / "summary.json").read_text())["security"]
    # 6 directed links, 50 steps each, one tag of a 179-byte packet a step: (26 + 1) / (2^61 - 1) each
    epsilon = 6 * 50 * 27 / (2 ** 61 - 1)
    assert security["regime"] == "information-theoretic" and security["epsilon"] == pytest.approx(epsilon, rel=1e-12)
    line = f"security: information-theoretic, ε ≤ {epsilon:.2g} ({epsilon * 3600 / 0.5:.2g} per hour): 6 links, " \
           "0 BB84 blocks spent, 300 tags; assumes 262144 pre-shared bits per link"
    assert security["line"] == line and line in capsys.readouterr().out.splitlines()


def test_link_tables_take_the_finite_key_epsilon(tmp_path):
    rates = []
    for extra in ([], ["--set", "eps_sec=1e-12"], ["--set", "eps_cor=1e-30"]):
        path = tmp_path / f"link{len(rates)}.json"
        assert main(["link", "--profiles", "snspd-ull", "--distances", "10", "--json", str(path), *extra]) == 0
        rates.append(json.loads(path.read_text())["rows"][0]["finite_bps"])
    block_s = 0.09838945977944885  # the block of snspd-ull at 10 km takes 98.4 ms whatever eps
    # eps_cor enters Eq. (1) alone: log2(2/1e-30) - log2(2/1e-15) = 15 log2(10) bits a block (the key length is
    # rounded down: within a bit)
    assert abs((rates[0] - rates[2]) * block_s - 15 * math.log2(10)) < 1.0
    assert (rates[0] - rates[1]) * block_s > 6 * math.log2(1000)  # and the bounds it loosens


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
    (["run", "three-node", "--set", "dt=fast"], "dt"),
    (["run", "three-node", "--engine", "ros", "--links", "1-9"], "no link 1>9"),
    (["plan", "three-node", "--attack", "forge:1>9"], "--attack: no link 1>9"),
    (["plan", "eve-single-qubit"], "not time-stepped"),
    (["run", "--plan", "no-such-plan.yaml"], "cannot read the plan"),
    (["run"], "which scenario?"),
    (["process", "--plan", "no-such-plan.yaml", "--name", "der1"], "cannot read the plan"),
    (["recorder", "--scenario", "three-node"], "needs --plan"),
    (["der", "--scenario", "three-node"], "which DER?"),
    (["der"], "give --plan P --node derN"),
    (["der", "--der-id", "0"], "expected a whole number >= 1"),
    (["run", "three-node", "--set", "check_fraction=0.1"], "need --controller qsdc-keyed"),
    (["run", "three-node", "--set", "check_fraction=1"], "must lie in [0, 1)"),
    (["run", "three-node", "--set", "channel_noise=-0.1"], "must lie in [0, 1]"),
    (["run", "three-node", "--set", "link_keys=qkd"], "pre-shared, bb84"),
    (["intercept", "three-node", "--links", "1>2", "--fraction", "2"], "fraction"),
    (["keys", "eve-single-qubit", "--out", "/tmp/x"], "no communication graph"),
    (["keys", "three-node", "--intercept-resend", "1>5", "--out", "/tmp/x"], "no link 1>5"),
    (["detect", "--fractions", "0,0.1"], "argument --fractions: expected a number > 0 and < 1, got '0' in '0,0.1'"),
    (["attack"], "--inproc SCENARIO"),
    (["run", "three-node", "--set", "eps_sec=1"], "must lie in (0, 1), got '1'"),
    (["link", "--set", "eps_cor=0"], "--set eps_cor=0: must lie in (0, 1), got '0'"),
    (["link", "--set", "t_end=3"], "qsdc link takes eps_sec and eps_cor"),
])
def test_errors_exit_2_with_one_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert re.match(r"qsdc( \w+)?: error:", err) and words in err and "Traceback" not in err


@pytest.mark.parametrize("argv, line", [
    (["sweep", "phase-ring", "--sizes", "3,nan"],
     "qsdc sweep: error: argument --sizes: expected a whole number, got 'nan' in '3,nan' (see qsdc sweep --help)"),
    (["sweep", "phase-ring", "--sizes", ","],
     "qsdc sweep: error: argument --sizes: expected numbers separated by commas, got ',' (see qsdc sweep --help)"),
    (["detect", "--fractions", "inf"],
     "qsdc detect: error: argument --fractions: expected a number > 0 and < 1, got 'inf' (see qsdc detect --help)"),
    (["detect", "--dt", "nan"],
     "qsdc detect: error: argument --dt: expected a time like '1 s', got 'nan' (see qsdc detect --help)"),
    (["detect", "--dt", "-5 ms"],
     "qsdc detect: error: argument --dt: expected a time > 0 s, got '-5 ms' (see qsdc detect --help)"),
    (["plan", "three-node", "--attack", "forge:1>2:nan"],
     "qsdc: error: --attack: the phase of attack 'forge:1>2:nan': expected a finite number, got 'nan'"),
    (["plan", "three-node", "--attack", "replay:1>2:2.5"],
     "qsdc: error: --attack: the lag of attack 'replay:1>2:2.5': expected a whole number >= 1, got '2.5'"),
    (["plan", "three-node", "--attack", "replay:1>2:-3"],
     "qsdc: error: --attack: the lag of attack 'replay:1>2:-3': expected a whole number >= 1, got '-3'"),
])
def test_a_number_out_of_range_is_one_line_naming_the_option(argv, line, capsys):
    assert main(argv) == 2
    assert capsys.readouterr().err == line + "\n"


#: a Python without ROS: rclpy and the message packages do not import
WITHOUT_ROS = ("import sys\n"
               "for name in ('rclpy', 'qsdc_msgs', 'std_msgs', 'diagnostic_msgs', 'rosgraph_msgs'):\n"
               "    sys.modules[name] = None\n")


@pytest.mark.parametrize("program,argv,words", [
    ("from qsdc_ros.cli import main", ["der", "--scenario", "three-node"], "which DER?"),
    ("from qsdc_ros.cli import main", ["process", "--plan", "no-such-plan.yaml", "--name", "x"], "cannot read"),
    ("from qsdc_ros.cli import main", ["forger", "--bogus"], "unrecognized arguments: --bogus"),
    ("from qsdc_ros.ros.nodes.command import parse as p; main = lambda a: p('der', a)", ["--der-id", "x"],
     "expected a whole number"),
    ("from qsdc_ros.ros.nodes.command import parse as p; main = lambda a: p('plant', a)", [], "give --plan P"),
])
def test_node_command_lines_are_read_before_ros_is_needed(program, argv, words):
    proc = subprocess.run([sys.executable, "-c", WITHOUT_ROS + program + f"\nsys.exit(main({argv!r}))"],
                          capture_output=True, text=True, timeout=deadline(120))
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and words in proc.stderr, proc.stderr


def test_plan_writes_a_plan_that_run_refuses_to_reshape(tmp_path, capsys):
    from qsdc_ros.plan import load_plan

    path = tmp_path / "plan.yaml"
    assert main(["plan", "ac-step-load", "--ders-per-process", "5", "--no-eavesdropper", "--set", "t_end=2",
                 "--out", str(path)]) == 0
    plan = load_plan(path)
    assert sorted(plan.processes) == ["ders1-5", "ders11-15", "ders6-10", "plant", "recorder"]
    assert plan.settings == {"t_end": "2"} and "eavesdropper" not in plan.nodes
    assert f"qsdc run --plan {path}" in capsys.readouterr().out
    assert main(["run", "--plan", str(path), "--set", "t_end=3"]) == 2
    err = capsys.readouterr().err
    assert "--set would change the plan" in err
    assert main(["plan", "three-node"]) == 0 and capsys.readouterr().out.startswith("# qsdc run plan")
    (tmp_path / "bad.yaml").write_text(path.read_text().replace("host: local", "host: moon", 1))
    assert main(["run", "--plan", str(tmp_path / "bad.yaml")]) == 2
    assert "unknown host 'moon'" in capsys.readouterr().err


def test_help_of_every_subcommand(capsys):
    proc = subprocess.run([sys.executable, "-m", "qsdc_ros.cli", "--help"], capture_output=True, text=True)
    assert proc.returncode == 0 and "usage: qsdc" in proc.stdout  # the module runs as a program
    for command in ("run", "scenarios", "bench", "plan", "process", "der", "host"):
        with pytest.raises(SystemExit) as stop:
            main([command, "--help"])
        assert stop.value.code == 0 and f"usage: qsdc {command}" in capsys.readouterr().out
    for command, words in (("intercept", "--attacker"), ("keys", "keys.json"), ("detect", "7/32"),
                           ("attack", "--inproc"), ("run", "check_fraction")):
        with pytest.raises(SystemExit) as stop:
            main([command, "--help"])
        assert stop.value.code == 0 and words in capsys.readouterr().out


@pytest.mark.parametrize("argv, line", [
    (["run", "three-node", "--set", "fibre_km=5"],
     "qsdc: error: --set: key 'fibre_km': unknown setting (did you mean fiber_km?); a phase scenario takes dt, "),
    (["plan", "ac-ring", "--set", "Microgrid=4"],
     "qsdc: error: --set: key 'Microgrid': unknown setting (did you mean microgrids?); an ac-ring scenario takes dt, "),
    (["run", "eve-single-qubit", "--set", "trails=3"],
     "qsdc: error: --set: key 'trails': unknown setting (did you mean trials?); an eve scenario takes phase, shots, "
     "trials, seed\n"),
    (["run", "three-node", "--set", "nodes=5"],  # phase-ring's: unknown to a phase scenario, and nothing is near
     "qsdc: error: --set: key 'nodes': unknown setting; a phase scenario takes dt, "),
    (["run", "three-node", "--set", "shots=many"], "qsdc: error: --set: key 'shots': expected a whole number, got "
                                                  "'many'\n"),
    (["run", "three-node", "--set", "dt=3 rad"], "qsdc: error: --set: key 'dt': "),
    (["run", "three-node", "--set", "key_mode=pad"], "qsdc: error: --set: key 'key_mode': 'pad' is not one of stream, "
                                                    "otp\n"),
])
def test_a_misspelt_or_mistyped_setting_is_one_line_naming_the_nearest_key(argv, line, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(line) and err.count("\n") == 1, err


def test_the_settings_table_of_the_docs_and_the_help_come_from_the_settings_metadata(capsys):
    from pathlib import Path

    from qsdc_ros.scenario.loader import KINDS, settings_table

    doc = (Path(__file__).resolve().parents[2] / "docs" / "cli.md").read_text()
    table = re.search(r"<!-- settings table: generated by settings_table\(\) -->\n(.*?)<!-- end of the settings "
                      r"table -->", doc, re.S)
    assert table and table.group(1) == settings_table(), "docs/cli.md's settings table is not settings_table()"
    names = {name for kind in KINDS.values() for name in kind.settings.names()}
    for command in ("run", "plan"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        listed = re.findall(r"^  (\w+) {2,}", capsys.readouterr().out.split("Settings for --set")[1], re.M)
        assert set(listed) == names, command
    assert "| `fiber_km` | km | a length 0 to 10000 | `0` |" in table.group(1)


def test_grid_run_columns_and_plots(tmp_path):
    out = tmp_path / "dc"
    assert main(["run", "dc-microgrid", "--controller", "none", "--out", str(out), "--set", "t_end=1", "-q"]) == 0
    with open(out / "trajectories.csv") as fh:
        header = next(csv.reader(fh))
    ids = range(1, 10)
    expected = ["t"] + [f"{p}_{i}" for p in ("phi", "v", "mI", "connected", "u") for i in ids]
    assert header[:len(expected)] == expected and header[len(expected):] == ["vbus_1", "vbus_2", "vbus_3"]
    summary = json.loads((out / "summary.json").read_text())
    assert {"final_voltage_dev", "final_bus_voltage_dev", "final_sharing_spread"} <= set(summary["metrics"])
    assert (out / "run.png").is_file() and (out / "communication_graph.png").is_file()


def test_compare_writes_table_and_overlay(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", "ac-step-load", "--controllers", "qsdc,none", "--out", str(out),
                 "--set", "t_end=12", "-q"]) == 0
    table = json.loads((out / "comparison.json").read_text())
    assert set(table["metrics"]["final_freq_dev_hz"]) == {"qsdc", "none"}
    assert table["metrics"]["final_freq_dev_hz"]["none"] > 0.1 > table["metrics"]["final_freq_dev_hz"]["qsdc"]
    md = (out / "comparison.md").read_text()
    assert "| final_freq_dev_hz |" in md and "QSDC" in md
    assert (out / "comparison.png").stat().st_size > 10_000
    assert (out / "qsdc" / "summary.json").is_file()
    assert "final_freq_dev_hz" in capsys.readouterr().out


def test_compare_defaults_to_the_controllers_the_scenario_lists(tmp_path):
    from qsdc_ros.scenario import load_scenario

    out = tmp_path / "cmp"
    assert main(["compare", "dc-microgrid", "--out", str(out), "--set", "t_end=0.2", "-q"]) == 0
    table = json.loads((out / "comparison.json").read_text())
    assert set(table["metrics"]["final_voltage_dev"]) == set(load_scenario("dc-microgrid").controllers)


def test_compare_refuses_a_controller_the_scenario_lacks(capsys):
    assert main(["compare", "dc-microgrid", "--controllers", "qsdc,dapi"]) == 2
    assert "does not apply" in capsys.readouterr().err


def test_intercept_writes_the_attacked_summary_with_its_alarms(tmp_path, capsys):
    out = tmp_path / "ic"
    assert main(["intercept", "three-node", "--controller", "qsdc-keyed", "--links", "1>2", "--attacker", "estimate",
                 "--set", "check_fraction=0.1", "--set", "t_end=2", "--out", str(out), "-q"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert [(a["link"], a["der"]) for a in summary["alarms"]] == [("1>2", 2)] and summary["alarms"][0]["t"] < 1
    assert json.loads((out / "clean" / "summary.json").read_text())["alarms"] == []
    report = json.loads((out / "intercept.json").read_text())
    assert report["attack"]["attacker"] == "estimate" and report["attack"]["pairs_intercepted"] == 200
    assert "alarm: DER 2 stopped using link 1>2" in capsys.readouterr().out


def test_keys_reports_every_link_and_why_one_refuses(tmp_path, capsys):
    out = tmp_path / "keys"
    assert main(["keys", "three-node", "--intercept-resend", "1>2", "--set", "bb84_qubits=8192", "--out", str(out),
                 "-q"]) == 0
    links = json.loads((out / "keys.json").read_text())["links"]
    assert set(links) == {"1>2", "2>1", "1>3", "3>1", "2>3", "3>2"}
    assert links["1>2"]["status"] == "aborted" and all(v["status"] == "ok" for k, v in links.items() if k != "1>2")
    assert {"qber", "sifted_bits", "final_bits", "status"} <= set(links["2>1"]) and links["2>1"]["qber"] == 0.0
    printed = capsys.readouterr().out
    assert "link 1>2 refuses to start: QBER" in printed and "| 1>2 |" in printed


def test_detect_writes_table_json_and_plot(tmp_path):
    out = tmp_path / "detect"
    assert main(["detect", "--fractions", "0.2,0.5", "--trials", "5", "--hours", "0.01", "--pairs", "200",
                 "--out", str(out), "-q"]) == 0
    table = json.loads((out / "detect.json").read_text())
    assert [r["check_fraction"] for r in table["rows"]] == [0.2, 0.5]
    assert set(table["failure_rates"]) == {"honest", "measure", "estimate"}
    assert (out / "detect.png").stat().st_size > 10_000 and "| 0.2 |" in (out / "detect.md").read_text()


def test_attack_inproc_captures_and_attacks_keyed_traffic(tmp_path):
    out = tmp_path / "att"
    assert main(["attack", "--inproc", "three-node", "--controller", "qsdc-keyed", "--set", "t_end=3",
                 "--out", str(out)]) == 0
    modes = json.loads((out / "attack.json").read_text())["modes"]
    assert modes["qsdc-keyed"]["tomographic"]["mae_rad"] > 1.0
    assert (out / "tracking.png").is_file()


def test_bench_without_the_source_trees_testbed_is_one_line_and_exit_2(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "testbed", None)  # as where qsdc_ros is installed without the source tree
    assert main(["bench", "quantum"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("qsdc: error: qsdc bench runs the benchmarks of the source tree's testbed/") and \
        err.count("\n") == 1


def test_every_benchmark_result_prints_its_table_and_writes_its_figures(tmp_path):
    """The tables of ``qsdc bench``, from figures shaped as each benchmark returns them (the benchmarks
    themselves take minutes or root)."""
    from testbed import results

    cpu = {"ders": 0.004, "plant": 0.002}
    ros = {"scenario": "ac-step-load", "controller": "qsdc", "ders": 15, "processes": 18, "ders_per_process": 1,
           "hosts": 1, "dt_s": 0.01, "executor": "events", "step_s": 0.02, "rtf": 0.5, "floor_step_s": 0.019,
           "ratio_to_floor": 0.95, "messages_per_step": 72.4, "cpu_s_per_step": cpu, "floor_cpu_s_per_step": cpu}
    whole = {"messages": 4000, "published": 3000, "topics": 30, "lost": 0, "unverified": [], "missing": {},
             "summary": "every published message recorded (3000 on 30 topics)"}
    short = {**whole, "lost": 17, "missing": {"/qsdc/channel/der1_to_der2": {"dropped": "0-16"}}, "udp_drops": 5977,
             "summary": "17 of 3000 published messages not recorded, on 1 of 30 topics (17 dropped)"}
    ros_bags = {**ros, "bags": {"run": whole, "eve": whole}, "floor_bags": {"run": whole, "eve": short}}
    size = {"ders": 15, "step_s": 0.0005, "rtf": 19.0, "setup_s": 0.1, "rss_mb": 80.0, "processes": 1}
    cases = [
        (results.QuantumBench({"dt_s": 0.01, "fast_step_s": 7e-6, "fast_exact_step_s": 4.7e-5,
                               "mesolve_step_s": 0.017, "ratio": 2400.0, "ratio_exact": 370.0}), "2400.0"),
        (results.GridBench({"scenario": "ac-step-load", "controller": "qsdc", "sim_s": 60.0, "steps": 6000,
                            "wall_s": 2.66, "step_us": 443.0, "rtf": 22.6}), "22.6x faster"),
        (results.RosBench(ros), "ratio floor/step 0.95"),
        (results.RosBench(ros_bags), "bags, run           : every published packet recorded (6000, read back from "
                                     "run/: 3000 on 30 topics, eve/: 3000 on 30 topics)"),
        (results.RosBench(ros_bags), "    eve/ /qsdc/channel/der1_to_der2: steps 0-16 (dropped)"),
        (results.RosBench(ros_bags), "(17 dropped) (its sockets dropped 5977 datagrams)"),
        (results.HostsBench({"hosts": 3, "processes": 7, "delay_ms": 5.0, "loss": 0.01, "step_s": 0.07,
                             "rtf": 0.14, "disconnects": 0, "wall_s": 43.0, "cpu_s_per_step": cpu}, plan="p.yaml"),
         "p.yaml: 3 hosts"),
        (results.ScaleBench({"controller": "qsdc", "t_end_s": 10.0, "inproc": {"5": size, "50": size},
                             "exponent": 0.61, "exponent_between": [15, 150], "ros": {"5": size}}), "DERs^0.61"),
        (results.MemoryBench({"microgrids": 500, "ders": 1500, "t_end_s": 300.0, "rtf": 2.26, "rss_start_mb": 72.0,
                              "rss_end_mb": 75.1, "rss_max_steps_mb": 76.0, "growth_mb": 3.1,
                              "growth_mb_per_sim_s": 0.01, "rss_mb": 91.0}), "growth +3.1 MB"),
        (results.RosMemoryBench({"scenario": "ac-plug-and-play", "t_end_s": 300.0, "wall_s": 840.0,
                                 "processes": {"plant": {"start_mb": 105.9, "end_mb": 106.6, "max_mb": 107.0,
                                                         "growth_mb": 0.7}},
                                 "recorded": {"run": {"messages": 10, "complete": True}},
                                 "packets": {"ders_reporting": 15, "published": 9, "recorded": 9},
                                 "disconnects": 0}), "recorded 9"),
        (results.SoakBench({"duration_s": 600.0, "seed": 5, "warmup_s": 120.0, "limit_mb": 5.0, "out": "soak",
                            "modes": {"chaos": {"faults": 97, "wall_s": 700.0, "failed": [],
                                                "memory": {"ok": True, "detail": "9 process lives measured"},
                                                "processes": {"plant": {"rss_60_s_mb": 118.0, "rss_600_s_mb": 121.0,
                                                                        "rss_end_mb": 121.2, "end_s": 690.0,
                                                                        "growth_mb": 0.8, "lives": 1,
                                                                        "lives_measured": 1, "ok": True},
                                                              "der9": {"rss_60_s_mb": None, "rss_600_s_mb": 112.0,
                                                                       "rss_end_mb": 112.0, "end_s": 690.0,
                                                                       "growth_mb": None, "lives": 9,
                                                                       "lives_measured": 0, "ok": None}}}}}),
         "plant             118.0     121.0    121.2  690.0s     0.8  1 (1)"),
        (results.NetnsBench({"delay_ms": 5.0, "plain_rtt_ms": {"median": 0.02, "p99": 2.1},
                             "shaped_rtt_ms": {"median": 10.4, "p99": 39.0}, "added_ms": 0.38,
                             "relay": {20000: {"sent": 20000, "received": 20000, "lost": 0,
                                               "cpu_us_per_frame": 6.8}}}), "relay at   20000 frames/s"),
    ]
    for result, words in cases:
        assert words in result.table()
        path = result.write_json(tmp_path / "figures.json")
        assert json.loads(path.read_text()) == json.loads(json.dumps(result.figures))


def test_qsdc_lifecycle_refuses_what_it_cannot_ask_in_one_line(tmp_path, capsys):
    from qsdc_ros.plan import build_plan

    played = build_plan("ac-step-load", "qsdc", domain_id=17).save(tmp_path / "plan.yaml")
    unplanned = build_plan("ac-step-load", "qsdc").save(tmp_path / "no-domain.yaml")
    cases = [(["lifecycle", str(played), "der3", "pause"],
              "qsdc lifecycle: error: unknown transition 'pause'; the transitions are activate, deactivate, shutdown"),
             (["lifecycle", str(played), "der99"],
              f"qsdc lifecycle: error: no node 'der99' in {played}; nodes: plant, der1, der2, der3, der4, der5, der6, "
              f"der7 ..."),
             (["lifecycle", str(unplanned), "der3"],
              f"qsdc lifecycle: error: {unplanned} names no ROS domain; give the plan.yaml the run wrote "
              f"(RUN/plan.yaml)")]
    for argv, line in cases:
        assert main(argv) == 2
        assert capsys.readouterr().err == line + "\n"


@pytest.mark.ros
def test_qsdc_lifecycle_of_a_plan_without_lifecycle_services_says_so(tmp_path, capsys):
    from qsdc_ros.plan import build_plan

    plan = build_plan("ac-step-load", "qsdc", domain_id=17, lifecycle=False).save(tmp_path / "plan.yaml")
    assert main(["lifecycle", str(plan), "der3", "deactivate"]) == 1
    assert capsys.readouterr().out == ("qsdc lifecycle: the plan's nodes offer no lifecycle services (it was made "
                                       "with --no-lifecycle)\n")


@pytest.mark.ros  # qsdc health reads /diagnostics with rclpy's deserialization
def test_health_prints_the_certificate_when_the_runs_summary_is_beside_its_recordings(tmp_path, capsys):
    import shutil
    from pathlib import Path

    from qsdc_ros.engine import run_inproc
    from qsdc_ros.scenario import load_scenario

    run = tmp_path / "three-node-qsdc"
    shutil.copytree(Path(__file__).resolve().parents[2] / "bags" / "three-node-qsdc", run)
    assert main(["health", str(run)]) == 0
    assert "security:" not in capsys.readouterr().out  # the sample has no summary.json: nothing to say
    result = run_inproc(load_scenario("three-node", {"t_end": "0.1"}), "qsdc")
    result.write(run)
    for path in (run, run / "run"):
        assert main(["health", str(path)]) == 0
        assert capsys.readouterr().out.splitlines()[-1] == result.certificate.line()
