"""``qsdc demo``: the main job, as ``./scripts/demo`` runs it.

Default: ac-step-load with QSDC as a multi-process ROS run (15 DER nodes in three processes,
the plant, the eavesdropper and the recorder), the same run in process for
comparison, a short results table, and where the plots and recordings are.
``--paper``: every scenario of the paper in process, with the baselines.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .engine.result import read_columns_csv

#: the demo's composition: every DER its own node, five per process
DEMO_DERS_PER_PROCESS = 5


def ros_demo(outdir: Path, progress_factory) -> int:
    """``./scripts/demo``: ac-step-load with QSDC as a multi-process ROS run (eavesdropper on), the same run in
    process, and a table of the paper's criteria and the agreement of the two; exit status 0 on success.
    """
    from .engine import run_inproc
    from .plan import build_plan
    from .ros.launch.launcher import run_ros
    from .scenario import load_scenario

    scenario = load_scenario("ac-step-load")
    ros_dir, in_dir = outdir / "ac-step-load-qsdc-ros", outdir / "ac-step-load-qsdc-inproc"
    plan = build_plan("ac-step-load", "qsdc", ders_per_process=DEMO_DERS_PER_PROCESS)
    der_processes = len({plan.node(n).process for n in plan.ders().values()})
    print(f"ac-step-load with QSDC as a multi-process ROS run: {len(plan.ders())} DER nodes in {der_processes} "
          f"processes, plant, eavesdropper, recorder ({scenario.n_steps} lockstep steps of "
          f"{scenario.run_settings.dt * 1e3:g} ms; about two minutes)")
    run_ros(plan, ros_dir, progress_factory("ros run"))
    inproc = run_inproc(scenario, "qsdc", progress_factory("in-process run"))
    inproc.write(in_dir)
    inproc.plot(in_dir)
    ros_summary = json.loads((ros_dir / "summary.json").read_text())
    m = ros_summary["metrics"]
    ros_cols = read_columns_csv(ros_dir / "trajectories.csv")
    diff = max(float(np.nanmax(np.abs(ros_cols[k] - v))) for k, v in inproc.columns.items())
    from .ros.recording.mcap_reader import Recording
    from .ros.tools.bag_audit import audit_run
    from .ros.tools.health import summary_line

    eve = Recording(ros_dir / "eve")
    rows = [
        ("final frequency deviation", f"{m['final_freq_dev_hz']:.2e} Hz", "< 0.01 Hz"),
        ("final sharing spread of n_i P_i", f"{m['final_sharing_spread']:.2e}", "< 0.01"),
        ("frequency nadir after the 40 kW step", f"{m['freq_nadir_hz']:.3f} Hz at {m['freq_nadir_time_s']:.2f} s", ""),
        ("restore time after each event", ", ".join(f"{r:.2f} s" for r in m["restore_time_s"]), "within 0.01 Hz"),
        ("ROS run vs in-process run", f"max |difference| {diff:.1e}", "<= 1e-9"),
        ("wall time of the lockstep", f"{ros_summary['wall_s']:.1f} s for {scenario.run_settings.t_end:g} s simulated",
         ""),
        ("channel packets the eavesdropper recorded", f"{len(eve.messages)} on {len(eve.topics())} links", ""),
    ]
    width = max(len(r[0]) for r in rows)
    print()
    print(f"{'quantity':<{width}}  measured")
    for name, value, goal in rows:
        print(f"{name:<{width}}  {value}" + (f"   (goal {goal})" if goal else ""))
    print()
    print("Plots:      " + "  ".join(str(p) for p in sorted(ros_dir.glob("*.png"))))
    print("Recordings: " + "  ".join(str(ros_dir / f) for f in ("eve", "run")) + "   (rosbag2 bag directories)")
    print("Numbers:    " + str(ros_dir / "summary.json") + "  " + str(ros_dir / "trajectories.csv"))
    print("Health:     " + summary_line(ros_dir) + " (once a second, recorded in run)")
    print("Recorded:   " + "; ".join(f"{bag.name}: {result.summary()}" for bag, result in audit_run(ros_dir)))
    for k, (command, why) in enumerate(next_commands(ros_dir)):
        print(f"{'Next:' if k == 0 else '':<12}{command}     ({why})")
    print(f"{'':<12}Foxglove: open {ros_dir / 'run' / 'run_0.mcap'} with the layout foxglove/qsdc-layout.json")
    return 0 if diff <= 1e-9 else 1


def next_commands(ros_dir: Path) -> list[tuple[str, str]]:
    """The commands the demo suggests after its ROS run in ``ros_dir``, as a person types them from the checkout
    (``./qsdc`` is the venv's ``qsdc``), each with what it does."""
    return [(f"./qsdc plot {ros_dir / 'run'}", "redraw the run from its recording"),
            (f"./qsdc health {ros_dir}", "what each node reported, what each recording lacks"),
            (f"./qsdc attack {ros_dir / 'eve'}", "the eavesdropper's attacks on what it recorded")]


def paper_demo(outdir: Path) -> int:
    """``qsdc demo --paper``: every paper scenario in process (comparisons for the microgrids); exit status."""
    from .engine import run_inproc
    from .engine.compare import compare
    from .eve.single_qubit import run_eve_experiment
    from .scenario import load_scenario

    for name in ("three-node", "two-node-mixed"):
        for controller in ("qsdc", "qdc"):
            result = run_inproc(load_scenario(name), controller)
            result.write(outdir / f"{name}-{controller}")
            result.plot(outdir / f"{name}-{controller}")
            print(f"{name} {controller}: final_phase_error {result.metrics['final_phase_error']:.3g} rad")
    s = load_scenario("eve-single-qubit").eve_settings
    eve = run_eve_experiment(s.phase, s.shots, s.trials, s.seed)
    eve.write(outdir / "eve-single-qubit")
    eve.plot(outdir / "eve-single-qubit")
    rnd = eve.metrics()["random_theta"]
    print(f"eve-single-qubit, random theta, {s.shots} shots: paper's attacker off by {rnd['paper_error']:.3f} rad, "
          f"two-axis attacker off by {rnd['two_axis_error']:.3f} rad")
    for name, controllers in (("ac-step-load", "qsdc,dapi,qdc,none"), ("ac-plug-and-play", "qsdc,dapi"),
                              ("ac-mixed", "qsdc,qdc"), ("dc-microgrid", "qsdc,qdc,none")):
        comparison = compare(load_scenario(name), controllers.split(","))
        comparison.write(outdir / name)
        comparison.plot(outdir / name)
        print(f"\n== {name} ==\n{comparison.markdown()}")
    print("Plots: " + "  ".join(str(p) for p in sorted(outdir.glob("*/*.png"))))
    return 0
