"""The ``qsdc`` command line."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from . import __version__

EXIT_USAGE = 2


def _parse_sets(pairs: list[str]) -> dict[str, str]:
    from .scenario.loader import parse_assignments

    return parse_assignments(pairs)


class Progress:
    """Progress on stderr: one rewritten line on a terminal, a few lines otherwise."""

    def __init__(self, label: str):
        self.label, self.tty, self.last = label, sys.stderr.isatty(), -1

    def __call__(self, done: int, total: int) -> None:
        pct = int(100 * done / total)
        if self.tty:
            sys.stderr.write(f"\r{self.label}: step {done}/{total} ({pct}%)")
            if done == total:
                sys.stderr.write("\n")
        elif pct // 25 > self.last // 25 or done == total:
            sys.stderr.write(f"{self.label}: step {done}/{total} ({pct}%)\n")
        self.last = pct
        sys.stderr.flush()


def cmd_scenarios(args) -> int:
    from .scenario import available_scenarios

    names = available_scenarios()
    width = max(len(n) for n in names)
    for name, title in names.items():
        print(f"{name:<{width}}  {title}")
    return 0


def _load_scenario(args):
    """The scenario named on the command line, with ``--set`` and ``--seed`` applied."""
    from .scenario import load_scenario

    overrides = _parse_sets(args.set)
    if args.seed is not None:
        overrides["seed"] = str(args.seed)
    return load_scenario(args.scenario, overrides)


def cmd_run(args) -> int:
    scenario = _load_scenario(args)
    if scenario.kind == "eve":
        from .security.eve_single_qubit import run_eve_experiment

        s = scenario.settings
        result = run_eve_experiment(s["phase"], s["shots"], s["trials"], s["seed"])
        controller = "qsdc+qdc"
    elif args.engine == "ros":
        return _run_ros(args, scenario)
    else:
        from .engine import run_inproc

        controller = args.controller or scenario.controllers[0]
        progress = None if args.quiet else Progress(f"{scenario.name} {controller}")
        result = run_inproc(scenario, controller, progress)
    outdir = Path(args.out) if args.out else Path("runs") / f"{scenario.name}-{controller}"
    files = result.write(outdir) + result.plot(outdir)
    print(f"{scenario.name} ({controller}): wrote {len(files)} files to {outdir}/")
    for path in files:
        print(f"  {path}")
    print("metrics: " + json.dumps(_headline(result.summary()["metrics"])))
    return 0


def _run_ros(args, scenario) -> int:
    from .engine.factory import check_controller, communication_edges, der_ids
    from .ros.launcher import LaunchError, run_ros
    from .scenario.graph import parse_links

    controller = args.controller or scenario.controllers[0]
    check_controller(scenario, controller)
    if scenario.model not in ("phase", "ac", "dc"):
        raise SystemExit(f"qsdc: error: {scenario.name} is not time-stepped; it has no ROS run")
    try:  # refused here, before any process starts
        parse_links(args.links, communication_edges(scenario))
    except ValueError as exc:
        print(f"qsdc: error: --links: {exc}", file=sys.stderr)
        return EXIT_USAGE
    ids = der_ids(scenario)
    settings = _parse_sets(args.set)
    if args.seed is not None:
        settings["seed"] = str(args.seed)
    outdir = Path(args.out) if args.out else Path("runs") / f"{scenario.name}-{controller}-ros"
    progress = None if args.quiet else Progress(f"{scenario.name} {controller} (ros, {len(ids)} DER processes)")
    try:
        run_ros(args.scenario, controller, settings, outdir, ids,
                progress, executor=args.executor, eavesdrop=not args.no_eavesdropper, links=args.links,
                realtime=args.realtime, keystore=args.keystore, attack=args.attack,
                intercept_resend=args.intercept_resend)
    except LaunchError as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return 1
    summary = json.loads((outdir / "summary.json").read_text())
    print(f"{scenario.name} ({controller}, ros): results in {outdir}/")
    for name in ("summary.json", "trajectories.csv", "eve.mcap", "run.mcap"):
        if (outdir / name).exists():
            print(f"  {outdir / name}")
    print("metrics: " + json.dumps(_headline(summary["metrics"])))
    return 0


def cmd_node(args, ros_args) -> int:
    from .ros import entry

    if args.command == "der":
        return entry.der_main(args, ros_args)
    if args.command == "plant":
        return entry.plant_main(args, ros_args)
    if args.command == "forger":
        return entry.forger_main(args, ros_args)
    return entry.recorder_main(args, ros_args, eavesdropper=args.command == "eavesdropper")


def cmd_replay(args) -> int:
    from .ros.replay import replay

    topics = [t for item in args.topics or [] for t in item.split(",") if t]
    try:
        counts = replay(args.bag, args.rate, topics or None, progress=None if args.quiet else Progress("replay"))
    except (ValueError, FileNotFoundError) as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    print(f"replayed {sum(counts.values())} messages on {len(counts)} topics from {args.bag}")
    return 0


def cmd_plot(args) -> int:
    from .ros.replot import NotARunRecording, result_from_recording

    try:
        result = result_from_recording(args.bag)
    except (NotARunRecording, ValueError, OSError, KeyError) as exc:  # ValueError: not an MCAP file
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    outdir = Path(args.out) if args.out else Path(args.bag).with_suffix("")
    files = result.write(outdir) + result.plot(outdir)
    print(f"redrew {result.scenario.name} ({result.controller}) from {args.bag}: {len(files)} files in {outdir}/")
    print("metrics: " + json.dumps(_headline(result.metrics)))
    return 0


def cmd_demo(args) -> int:
    from . import demo

    outdir = Path(args.out)
    if args.paper:
        return demo.paper_demo(outdir)
    from .ros.launcher import LaunchError

    try:
        return demo.ros_demo(outdir, lambda label: None if args.quiet else Progress(label))
    except LaunchError as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return 1


def cmd_attack(args) -> int:
    from .ros.attack_io import NotAnEavesdropperRecording, attack_recordings, write_report

    try:
        report, notes = attack_recordings(args.bags, args.links, args.copies, args.window, args.seed)
    except (NotAnEavesdropperRecording, FileNotFoundError, ValueError) as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    outdir = Path(args.out) if args.out else Path(args.bags[0]).parent / "attack"
    files = write_report(report, outdir, notes)
    print(report.markdown())
    for note in notes:
        print(f"note: {note}")
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def cmd_keystore(args) -> int:
    from .engine.factory import communication_edges
    from .security.keystore import Keystore

    scenario = _load_scenario(args)
    edges = communication_edges(scenario)
    Keystore.generate(edges).save(args.out)
    print(f"wrote {args.out}: {2 * len(edges)} link keys for {scenario.name} (keep it secret)")
    return 0


def cmd_intercept(args) -> int:
    from .engine import run_inproc
    from .scenario.graph import parse_links
    from .security.intercept_resend import InterceptResend

    scenario = _load_scenario(args)
    controller = args.controller or scenario.controllers[0]
    from .engine.factory import check_controller, communication_edges

    check_controller(scenario, controller)
    if controller not in ("qsdc", "qdc", "qsdc-keyed"):
        raise SystemExit(f"qsdc: error: intercept-resend needs a quantum controller, not {controller}")
    try:
        links = parse_links(args.links, communication_edges(scenario))
    except ValueError as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    eve = InterceptResend(links, seed=scenario.settings["seed"])
    clean = run_inproc(scenario, controller)
    attacked = run_inproc(scenario, controller, channel=eve)
    outdir = Path(args.out) if args.out else Path("runs") / f"{scenario.name}-{controller}-intercept"
    clean.write(outdir / "clean")
    attacked.write(outdir / "intercepted")
    attacked.plot(outdir / "intercepted")
    detection = eve.summary(scenario.n_steps)
    keys = [k for k in ("final_freq_dev_hz", "final_sharing_spread", "final_voltage_dev", "final_phase_error")
            if k in clean.metrics]
    table = {"metrics": {k: {"clean": clean.metrics[k], "intercept-resend": attacked.metrics[k]} for k in keys},
             "detection": detection, "links": "all" if links is None else [f"{i}>{j}" for i, j in links]}
    (outdir / "intercept.json").write_text(json.dumps(table, indent=2) + "\n")
    print(f"| metric | clean | intercept-resend |\n|---|---|---|")
    for k in keys:
        print(f"| {k} | {clean.metrics[k]:.4g} | {attacked.metrics[k]:.4g} |")
    print(f"\nEve intercepted {detection['pairs_intercepted']} pairs; a swap test on the twins of a forwarded pair "
          f"fails with probability {detection['swap_test_failure_per_pair']:.3f} (0 for honest twins), so the DERs "
          f"notice within one step with probability {detection['detected_within_one_step']:.3f}.")
    print(f"wrote {outdir}/intercept.json and the two runs")
    return 0


def cmd_compare(args) -> int:
    from .engine.compare import compare

    scenario = _load_scenario(args)
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()] if args.controllers else \
        list(scenario.controllers)
    progress = None if args.quiet else (lambda c: Progress(f"{scenario.name} {c}"))
    comparison = compare(scenario, controllers, progress)
    outdir = Path(args.out) if args.out else Path("runs") / f"{scenario.name}-compare"
    comparison.write(outdir)
    comparison.plot(outdir)
    print(comparison.markdown())
    print(f"wrote {outdir}/comparison.md, comparison.json, comparison.png and one folder per controller")
    return 0


def cmd_sweep(args) -> int:
    from .engine.sweep import size_setting, sweep
    from .scenario import load_scenario

    overrides = _parse_sets(args.set)
    if args.seed is not None:
        overrides["seed"] = str(args.seed)
    base = load_scenario(args.scenario, overrides)
    try:
        setting = size_setting(base)
        sizes = [int(x) for x in args.sizes.split(",") if x.strip()]
    except ValueError as exc:
        print(f"qsdc: error: {exc}" if "family" in str(exc) else f"qsdc: error: --sizes: expected whole numbers "
              f"separated by commas, got {args.sizes!r}", file=sys.stderr)
        return EXIT_USAGE
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()] if args.controllers else \
        [base.controllers[0]]
    progress = None if args.quiet else (lambda c, n: print(f"{base.name}: {c}, {setting} = {n}", file=sys.stderr))
    result = sweep(args.scenario, sizes, controllers, overrides, progress)
    outdir = Path(args.out) if args.out else Path("runs") / f"{base.name}-sweep"
    files = result.write(outdir) + result.plot(outdir)
    print(result.markdown())
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def _headline(metrics: dict) -> dict:
    """The scalar metrics, for one printed line."""
    out = {}
    for key, value in metrics.items():
        if isinstance(value, float):
            out[key] = float(f"{value:.6g}")
        elif isinstance(value, dict) and all(isinstance(v, float) for v in value.values()) and "x" in value:
            out[key] = {k: float(f"{v:.4g}") for k, v in value.items() if k.endswith(("_error", "_mae"))}
    return out


def cmd_bench(args) -> int:
    from . import bench

    args.t_end_given = args.t_end is not None
    args.t_end = args.t_end if args.t_end is not None else 10.0
    if args.what == "quantum":
        result = bench.bench_quantum()
        print(f"4-qubit local register, one step of dt = {result['dt_s'] * 1e3:g} ms:")
        print(f"  fast path, first order : {result['fast_step_s'] * 1e6:10.1f} us per step")
        print(f"  fast path, exact       : {result['fast_exact_step_s'] * 1e6:10.1f} us per step")
        print(f"  qutip.mesolve          : {result['mesolve_step_s'] * 1e6:10.1f} us per step")
        print(f"  ratio mesolve / fast   : {result['ratio']:10.1f} (first order), {result['ratio_exact']:.1f} (exact)")
    elif args.what == "grid":
        result = bench.bench_grid()
        print(f"{result['scenario']}, {result['controller']}, in process, exact expectations, "
              f"{result['sim_s']:g} s simulated in {result['steps']} steps:")
        print(f"  wall time          : {result['wall_s']:.2f} s ({result['step_us']:.0f} us per step)")
        print(f"  real-time factor   : {result['rtf']:.1f}x faster than real time")
    elif args.what == "ros":
        result = bench.bench_ros(executor=args.executor)
        print(f"ac-step-load, 15 DER processes + plant + eavesdropper + recorder, dt = {result['dt_s'] * 1e3:g} ms, "
              f"{result['executor']} executor:")
        print(f"  step                : {result['step_s'] * 1e3:.1f} ms  (real-time factor {result['rtf']:.2f})")
        print(f"  floor (no compute)  : {result['floor_step_s'] * 1e3:.1f} ms  "
              f"(ratio floor/step {result['ratio_to_floor']:.2f})")
        print(f"  messages per step   : {result['messages_per_step']:.0f}")
        for label, key in (("CPU per step, run  ", "cpu_s_per_step"), ("CPU per step, floor", "floor_cpu_s_per_step")):
            parts = ", ".join(f"{role} {v * 1e3:.1f} ms" for role, v in result[key].items())
            print(f"  {label} : {parts}")
    elif args.what == "scale":
        result = bench.bench_scale(t_end=args.t_end)
        print(f"ac-ring in process, {result['controller']}, {args.t_end:g} s simulated per size, "
              f"each size in a fresh process:")
        print(f"  {'M':>4} {'DERs':>5} {'step (ms)':>10} {'RTF':>7} {'set-up (s)':>11} {'peak RSS (MB)':>14}")
        for m, r in result["inproc"].items():
            print(f"  {m:>4} {r['ders']:>5} {r['step_s'] * 1e3:10.3f} {r['rtf']:7.2f} {r['setup_s']:11.2f} "
                  f"{r['rss_mb']:14.0f}")
        a, b = result["exponent_between"]
        print(f"  cost ~ DERs^{result['exponent']:.2f} between {a} and {b} DERs")
        print("  ROS: " + "; ".join(f"M = {m}: {r['todo']}" if r.get("rtf") is None else f"M = {m}: RTF {r['rtf']:.2f}"
                                    for m, r in result["ros"].items()))
    elif args.what == "memory":
        result = bench.bench_memory(args.microgrids, args.t_end if args.t_end_given else 300.0)
        print(f"ac-ring, M = {result['microgrids']} ({result['ders']} DERs), {result['t_end_s']:g} s simulated in "
              f"process ({result['rtf']:.2f}x real time), resident memory sampled during the steps:")
        print(f"  after set-up {result['rss_start_mb']:.0f} MB, at the end {result['rss_end_mb']:.0f} MB, largest "
              f"{result['rss_max_steps_mb']:.0f} MB: growth {result['growth_mb']:+.1f} MB "
              f"({result['growth_mb_per_sim_s'] * 1e3:+.2f} kB per simulated s)")
        print(f"  peak of the process, metrics over the streamed rows included: {result['rss_mb']:.0f} MB")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


def _add_node_parsers(sub) -> None:
    """The processes of a ROS run; the launcher starts them, and they can be started by hand."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--scenario", help="scenario name or .yaml path (ROS parameter 'scenario')")
    common.add_argument("--controller", help="qsdc, qdc, dapi or none (default: the scenario's first)")
    common.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="as for qsdc run")
    common.add_argument("--executor", choices=["events", "single"], default="events")
    common.add_argument("--skeleton", action="store_true",
                        help="benchmark floor: same topics and messages, no computation (der, plant)")
    common.add_argument("--recorded", action="store_true",
                        help="a run recorder listens: announce ready only once it is matched (der, plant)")
    tail = "Anything after --ros-args goes to ROS, e.g. --ros-args -p der_id:=3 or --ros-args --params-file f.yaml."
    p = sub.add_parser("der", parents=[common], help="(ROS) one DER node",
                       description="One DER node: its controller and quantum register. " + tail)
    p.add_argument("--der-id", type=int, help="1-based DER id (ROS parameter 'der_id')")
    p.add_argument("--neighbour-timeout", type=float, help="s to wait for a silent neighbour (default 1.0)")
    p.add_argument("--keystore", help="authenticate channel packets with the per-link keys of this file")
    p.add_argument("--listen-prefix", help="topic prefix of incoming channel links (default /qsdc/channel)")
    p.add_argument("--tapped-links", metavar="LINKS",
                   help="links an eavesdropper taps (1-2,3>4 or all): announce ready only once it is matched")
    p.add_argument("--attacked-links", metavar="LINKS",
                   help="links a forger publishes on and listens to: announce ready only once it is matched")
    p.set_defaults(func=cmd_node)
    p = sub.add_parser("forger", parents=[common], help="(ROS) false data injection on one link",
                       description="Publish forged packets (--kind forge: twins encoding --phase) or replays of "
                                   "old packets (--kind replay) on one channel link, ahead of the genuine ones. "
                                   + tail)
    p.add_argument("--link", required=True, help="the attacked link, I>J")
    p.add_argument("--kind", choices=["forge", "replay"], default="forge")
    p.add_argument("--phase", type=float, default=0.0, help="phase (rad) the forged twins encode (default 0)")
    p.add_argument("--lead", type=int, default=3, help="steps ahead forged packets are sent (default 3)")
    p.add_argument("--lag", type=int, default=50, help="age in steps of replayed packets (default 50)")
    p.set_defaults(func=cmd_node)
    p = sub.add_parser("plant", parents=[common], help="(ROS) the plant node, pacing the lockstep",
                       description="The plant node: model, events, lockstep, /clock; writes the run's outputs. "
                                   + tail)
    p.add_argument("--out", help="output folder for summary.json, trajectories.csv and plots")
    p.add_argument("--timeout", type=float, help="s a DER may take to answer a step (default 2.0)")
    p.add_argument("--realtime", action="store_true", help="pace the steps to the wall clock")
    p.add_argument("--expect", action="append", default=[], help="a node name that must announce ready")
    p.set_defaults(func=cmd_node)
    for name, what in (("eavesdropper", "taps channel links and records them to MCAP"),
                       ("recorder", "records measurements, commands, telemetry, plant state and /clock to MCAP")):
        p = sub.add_parser(name, parents=[common], help=f"(ROS) {what}", description=f"The {name}: {what}. " + tail)
        p.add_argument("--out", required=True, help="MCAP file to write")
        if name == "eavesdropper":
            p.add_argument("--links", help="links to tap, e.g. 1-2,3>4 (default all)")
            p.add_argument("--attacked-links", metavar="LINKS",
                           help="links a forger also publishes on: announce ready once both writers are matched")
            p.add_argument("--intercept-resend", action="store_true",
                           help="measure each copy once and forward the collapsed states on /qsdc/intercepted/...")
        p.set_defaults(func=cmd_node)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="qsdc",
        description="Quantum-secure distributed control (QSDC) of microgrids: run the paper's scenarios in "
                    "process or as a multi-process ROS 2 network, record what an eavesdropper sees, replay and "
                    "attack the recordings, compare controllers, benchmark.",
        epilog="Examples:\n  qsdc scenarios\n  qsdc run three-node\n  qsdc run two-node-mixed --controller qdc\n"
               "  qsdc run three-node --set t_end=20 --set dt='5 ms'\n"
               "  qsdc compare ac-step-load --controllers qsdc,dapi,none\n"
               "  qsdc run ac-step-load --engine ros --out runs/ac\n"
               "  qsdc attack runs/ac/eve.mcap\n  qsdc plot runs/ac/run.mcap\n  qsdc bench quantum --json bench.json",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"qsdc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("scenarios", help="list the built-in scenarios, one line each",
                       description="List the built-in scenarios with their paper figure.")
    p.set_defaults(func=cmd_scenarios)

    p = sub.add_parser(
        "run", help="run a scenario and write summary.json, trajectories.csv and plots",
        description="Run SCENARIO (a name from `qsdc scenarios` or a .yaml path) in process and write "
                    "DIR/summary.json, DIR/trajectories.csv (t, then phi_<id> ...), DIR/telemetry.csv and PNG plots.",
        epilog="Settings for --set (bare numbers are in s or rad; units allowed, e.g. dt='5 ms'):\n"
               "  dt, t_end      control step and duration (s)\n"
               "  shots          shots per twin measurement, 0 = exact expectations\n"
               "  seed           seed of all random streams\n"
               "  integrator     first-order (the paper's step, needs K*dt <= 1) or exact\n"
               "  key_seed       pre-shared secret of the qsdc-keyed network phase key\n"
               "eve-single-qubit takes: phase (rad), shots, trials, seed.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--controller", choices=["qsdc", "qdc", "qsdc-keyed", "dapi", "none"],
                   help="secondary controller (default: the scenario's first); see `qsdc scenarios` for which apply")
    p.add_argument("--seed", type=int, help="seed (same as --set seed=N)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-CONTROLLER)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a setting; repeatable")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.add_argument("--engine", choices=["inproc", "ros"], default="inproc",
                   help="inproc (default): one process; ros: one OS process per DER, plant, eavesdropper, recorder")
    p.add_argument("--executor", choices=["events", "single"], default="events",
                   help="ros engine: rclpy executor of every node (default events)")
    p.add_argument("--no-eavesdropper", action="store_true", help="ros engine: do not tap the links")
    p.add_argument("--links", help="ros engine: links the eavesdropper taps, e.g. 1-2,3>4 (default all)")
    p.add_argument("--realtime", action="store_true", help="ros engine: pace the steps to the wall clock")
    p.add_argument("--keystore", help="ros engine: authenticate channel packets with this keystore (qsdc keystore)")
    p.add_argument("--attack", help="ros engine: false data injection, forge:I>J[:PHASE] or replay:I>J[:LAG]")
    p.add_argument("--intercept-resend", action="store_true",
                   help="ros engine: the eavesdropper measures every copy and forwards the collapsed states")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser(
        "compare", help="run several controllers on one scenario, overlay plot and metrics table",
        description="Run SCENARIO with each controller (same seed) and write DIR/comparison.md, "
                    "DIR/comparison.json, DIR/comparison.png and each run in DIR/CONTROLLER/.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--controllers", help="comma-separated, e.g. qsdc,dapi,qdc,none "
                                         "(default: every controller the scenario lists)")
    p.add_argument("--seed", type=int, help="seed (same as --set seed=N)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-compare)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a setting; repeatable")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser(
        "sweep", help="run a scenario family (phase-ring, ac-ring) over its sizes; table and plot",
        description="Run the family SCENARIO in process at each size of --sizes (phase-ring: nodes N; ac-ring: "
                    "microgrids M) and write DIR/sweep.json, DIR/sweep.md and DIR/sweep.png: for phase-ring the "
                    "measured convergence rate against N next to the paper's Appendix B bound, for ac-ring the "
                    "final frequency deviation and the restore time after the load step against M.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--sizes", required=True, help="comma-separated sizes, e.g. 3,10,30,100,300,1000,1500")
    p.add_argument("--controllers", help="comma-separated (default: the scenario's first)")
    p.add_argument("--seed", type=int, help="seed (same as --set seed=N)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-sweep)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a setting; repeatable")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_sweep)

    _add_node_parsers(sub)

    p = sub.add_parser("demo", help="the main job: ac-step-load with QSDC as a multi-process ROS run",
                       description="Run ac-step-load with QSDC as a multi-process ROS run with the eavesdropper, "
                                   "the same run in process, and print a results table and where the plots and "
                                   "MCAP files are. --paper: every paper scenario in process instead.")
    p.add_argument("--paper", action="store_true", help="all paper scenarios in process, with the baselines")
    p.add_argument("--out", default="runs/demo", metavar="DIR", help="output folder (default runs/demo)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_demo)

    p = sub.add_parser("replay", help="republish a recording's messages on their topics",
                       description="Republish the messages of BAG (an MCAP file) into the current ROS domain "
                                   "(ROS_DOMAIN_ID) with their original relative timing.")
    p.add_argument("bag", metavar="BAG.mcap")
    p.add_argument("--rate", type=float, default=1.0, help="speed factor; 0 = as fast as possible (default 1)")
    p.add_argument("--topics", nargs="+", help="only these topics")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("attack", help="run the eavesdropping attacks on recorded channel traffic",
                       description="Attack the channel links of eavesdropper recordings (eve.mcap): the paper's "
                                   "one-axis attacker, a tomographic (sigma_x and sigma_y) attacker and a "
                                   "sliding-window tracking attacker; each copy is measured once. True phases for "
                                   "scoring come from the run.mcap beside each file. DAPI links are simply read.")
    p.add_argument("bags", nargs="+", metavar="BAG.mcap", help="one or more eve.mcap files (one mode each)")
    p.add_argument("--links", help="only these links, e.g. 1-2,3>4 (default all)")
    p.add_argument("--copies", type=int, default=2000, help="copies per link for the headline numbers (default 2000)")
    p.add_argument("--window", type=int, default=200, help="copies per window of the tracking attacker (default 200)")
    p.add_argument("--seed", type=int, default=0, help="seed of the simulated measurement outcomes")
    p.add_argument("--out", metavar="DIR", help="output folder (default: attack/ beside the first BAG)")
    p.set_defaults(func=cmd_attack)

    p = sub.add_parser("intercept", help="intercept-resend: what Eve measuring and forwarding does to control",
                       description="Run SCENARIO in process twice, clean and with Eve measuring every copy on the "
                                   "chosen links once (sigma_x on the first twin, sigma_y on the second) and "
                                   "forwarding the collapsed states; compare control and report how surely a swap "
                                   "test on received twins would reveal her.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--controller", choices=["qsdc", "qdc", "qsdc-keyed"])
    p.add_argument("--links", help="links she sits on, e.g. 1-2,3>4 (default all)")
    p.add_argument("--seed", type=int)
    p.add_argument("--set", action="append", metavar="KEY=VALUE")
    p.add_argument("--out", metavar="DIR")
    p.set_defaults(func=cmd_intercept)

    p = sub.add_parser("keystore", help="make a keystore of fresh per-link keys for packet authentication",
                       description="Write a YAML keystore with a fresh random HMAC-SHA256 key for every directed "
                                   "link of SCENARIO's communication graph.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--out", required=True, metavar="FILE")
    p.set_defaults(func=cmd_keystore, set=None, seed=None)

    p = sub.add_parser("plot", help="redraw a run's plots (and CSV, metrics) from its recording",
                       description="Rebuild trajectories, telemetry, metrics and plots of a ROS run from the run "
                                   "recorder's MCAP (run.mcap).")
    p.add_argument("bag", metavar="BAG.mcap")
    p.add_argument("--out", metavar="DIR", help="output folder (default: next to BAG, named after it)")
    p.set_defaults(func=cmd_plot)

    p = sub.add_parser("bench", help="measure speed (not a test)",
                       description="quantum: one step of a 4-qubit local register, fast path vs qutip.mesolve.\n"
                                   "grid: 60 s of ac-step-load with QSDC in process; wall time and real-time factor.\n"
                                   "ros: 15-DER ac-step-load as a multi-process ROS run at dt = 10 ms, against\n"
                                   "     a skeleton of the same processes and messages with no computation.\n"
                                   "scale: ac-ring in process at M = 5, 50, 500 (15, 150, 1500 DERs), each in a fresh\n"
                                   "     process: step time, real-time factor, set-up time, peak RSS, cost exponent.\n"
                                   "memory: a long in-process ac-ring run (default M = 500, 300 s simulated) in a\n"
                                   "     fresh process: resident memory sampled during the steps, and its peak.",
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("what", choices=["quantum", "grid", "ros", "scale", "memory"])
    p.add_argument("--t-end", type=float, help="scale: simulated seconds per size (default 10); "
                                               "memory: simulated seconds (default 300)")
    p.add_argument("--microgrids", type=int, default=500, help="memory: M of the ac-ring run (default 500)")
    p.add_argument("--executor", choices=["events", "single"], default="events", help="ros: executor of the nodes")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    p.set_defaults(func=cmd_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    from .engine.factory import UnsupportedController
    from .quantum.register import StepTooLargeError
    from .scenario import ScenarioError

    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args = []
    if "--ros-args" in argv:
        cut = argv.index("--ros-args")
        argv, ros_args = argv[:cut], argv[cut:]
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_USAGE
    try:
        if args.func is cmd_node:
            return cmd_node(args, ros_args)
        return args.func(args)
    except (ScenarioError, UnsupportedController, StepTooLargeError) as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("qsdc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
