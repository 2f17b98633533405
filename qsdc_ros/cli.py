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
    if args.plan:
        if args.scenario:
            print("qsdc: error: give a SCENARIO or --plan, not both (the plan names its scenario)", file=sys.stderr)
            return EXIT_USAGE
        shaping = [f"--{k.replace('_', '-')}" for k, v in vars(args).items()
                   if k in PLAN_SHAPING and v not in (None, False, [], PLAN_SHAPING[k])]
        if shaping:
            print(f"qsdc: error: {', '.join(shaping)} would change the plan; edit {args.plan} or write a new one "
                  f"with qsdc plan", file=sys.stderr)
            return EXIT_USAGE
        from .plan import load_plan

        return _run_plan(args, load_plan(args.plan))
    if not args.scenario:
        print("qsdc: error: which scenario? (qsdc run SCENARIO, or qsdc run --plan plan.yaml)", file=sys.stderr)
        return EXIT_USAGE
    scenario = _load_scenario(args)
    if scenario.kind == "eve":
        from .security.eve_single_qubit import run_eve_experiment

        s = scenario.settings
        result = run_eve_experiment(s["phase"], s["shots"], s["trials"], s["seed"])
        controller = "qsdc+qdc"
    elif args.engine == "ros":
        return _run_plan(args, _plan_from_args(args))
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


#: options of qsdc run that shape a plan, with their defaults (refused together with --plan)
PLAN_SHAPING = {"controller": None, "seed": None, "set": None, "ders_per_process": 1, "compose": None,
                "executor": "events", "no_eavesdropper": False, "no_recorder": False, "links": None,
                "realtime": False, "timeout": 2.0, "keystore": None, "attack": None, "intercept_resend": False,
                "foxglove": None}


def _plan_from_args(args):
    """The run plan the ``qsdc plan`` / ``qsdc run --engine ros`` options describe (PlanError if they do not fit)."""
    from .plan import build_plan

    settings = _parse_sets(args.set)
    if args.seed is not None:
        settings["seed"] = str(args.seed)
    return build_plan(args.scenario, args.controller, settings, ders_per_process=args.ders_per_process,
                      eavesdropper=not args.no_eavesdropper, links=args.links, recorder=not args.no_recorder,
                      attack=args.attack, intercept_resend=args.intercept_resend, keystore=args.keystore,
                      executor=args.executor, realtime=args.realtime, timeout=args.timeout, compose=args.compose,
                      hosts=getattr(args, "host", None), discovery=getattr(args, "discovery", None),
                      domain_id=getattr(args, "domain_id", None), output=getattr(args, "output", None),
                      foxglove=args.foxglove)


def cmd_plan(args) -> int:
    plan = _plan_from_args(args)
    if args.out:
        plan.save(args.out)
        print(f"wrote {args.out}: {plan.scenario} with {plan.controller}, {len(plan.ders())} DER nodes in "
              f"{len(plan.processes)} processes, {len(plan.topics)} topics; run it with `qsdc run --plan {args.out}`")
    else:
        sys.stdout.write(plan.dumps())
    return 0


def _run_plan(args, plan) -> int:
    from .ros.launcher import LaunchError, run_ros

    label = f"{plan.scenario}-{plan.controller}-ros"
    outdir = Path(args.out) if args.out else Path(plan.output) if plan.output else Path("runs") / Path(label).name
    ders = len(plan.ders())
    shape = f"{ders} DERs in {sum(1 for p in plan.processes if all(n.startswith('der') for n in plan.process(p).nodes))} " \
            f"processes"
    progress = None if args.quiet else Progress(f"{Path(plan.scenario).stem} {plan.controller} (ros, {shape})")
    live = [n.foxglove for n in plan.by_role("recorder") if n.foxglove]
    if live:
        from .ros.live_view import check_address

        try:
            check_address(live[0])
        except ValueError as exc:
            print(f"qsdc: error: {exc}", file=sys.stderr)
            return EXIT_USAGE
        print(f"live view: ws://{live[0]} (Foxglove: Open connection > Foxglove WebSocket; layout: "
              f"foxglove/qsdc-layout.json)", file=sys.stderr, flush=True)
    try:
        end = run_ros(plan, outdir, progress)
    except LaunchError as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return 1
    if end.lost:
        print(f"qsdc: warning: not answering at the end (left out by the plant): {', '.join(end.lost)}",
              file=sys.stderr)
    summary = json.loads((outdir / "summary.json").read_text())
    print(f"{summary['scenario']} ({plan.controller}, ros): results in {outdir}/")
    for name in ("plan.yaml", "summary.json", "trajectories.csv", "eve", "run"):
        if (outdir / name).exists():
            print(f"  {outdir / name}")
    print("metrics: " + json.dumps(_headline(summary["metrics"])))
    return 0


def cmd_host(args) -> int:
    from .plan import load_plan
    from .ros.launcher import LaunchError, run_ros

    plan = load_plan(args.plan)
    plan.host(args.name)
    me = f"qsdc host {args.name}"
    if plan.ros.domain_id is None:
        print(f"{me}: error: {args.plan} has no ROS domain id; every host must use the same one "
              f"(qsdc plan ... --domain-id N)", file=sys.stderr)
        return EXIT_USAGE
    outdir = Path(args.out) if args.out else Path(plan.output) if plan.output else \
        Path("runs") / f"{Path(plan.scenario).stem}-{plan.controller}-ros"
    processes = plan.processes_on(args.name)
    has_plant = plan.plant.process in {p.name for p in processes}
    label = f"{me} ({len(processes)} processes)"
    progress = None if args.quiet or not has_plant else Progress(label)
    if not args.quiet:
        print(f"{me}: starting {', '.join(p.name for p in processes)} in ROS domain {plan.ros.domain_id} "
              f"({plan.ros.discovery} discovery); outputs in {outdir}/", file=sys.stderr, flush=True)
    try:
        end = run_ros(plan, outdir, progress, host=args.name)
    except LaunchError as exc:
        print(f"{me}: error: {exc}", file=sys.stderr)
        return 1
    if end.lost:
        lost = {n: plan.host_of(n) for n in end.lost}
        hosts = sorted(set(lost.values()))
        print(f"{me}: error: the run {end.status}, but these nodes were lost: " + "; ".join(
            f"host {h}: {', '.join(n for n, hh in lost.items() if hh == h)}" for h in hosts), file=sys.stderr)
        return 1
    print(f"{me}: run {end.status} ({end.detail}); stopped its processes")
    return 0


def cmd_collect(args) -> int:
    from .ros.collect import collect

    try:
        files = collect([Path(d) for d in args.dirs], Path(args.out))
    except ValueError as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    print(f"collected {len(files)} files into {args.out}/ (qsdc plot {args.out}/run, "
          f"qsdc attack {args.out}/eve)")
    return 0


def cmd_node(args, ros_args) -> int:
    from .ros import entry

    if args.command == "process":
        return entry.process_main(args, ros_args)
    return entry.node_main(args, ros_args)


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
    from .ros.bag_dir import bag_root

    root = bag_root(args.bag)
    outdir = Path(args.out) if args.out else root.with_name(f"{root.name.removesuffix('.mcap')}-plot")
    files = result.write(outdir) + result.plot(outdir)
    print(f"redrew {result.scenario.name} ({result.controller}) from {args.bag}: {len(files)} files in {outdir}/")
    print("metrics: " + json.dumps(_headline(result.metrics)))
    return 0


def cmd_health(args) -> int:
    from .ros.health import NoDiagnostics, read_health, report

    try:
        nodes, missing = read_health(args.run)
    except (NoDiagnostics, ValueError, OSError) as exc:  # ValueError: not an MCAP file or bag
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    text, healthy = report(nodes, missing)
    print(text)
    return 0 if healthy else 1


def cmd_layout(args) -> int:
    from .engine.factory import der_ids
    from .ros.foxglove_layout import layout_text

    scenario = _load_scenario(args)
    if scenario.kind not in ("phase", "ac", "dc"):
        print(f"qsdc: error: {scenario.name} has no DERs and no ROS run to show", file=sys.stderr)
        return EXIT_USAGE
    try:
        text = layout_text(der_ids(scenario), args.bloch_der)
    except ValueError as exc:
        print(f"qsdc: error: --bloch-der: {exc}", file=sys.stderr)
        return EXIT_USAGE
    if not args.out:
        sys.stdout.write(text)
        return 0
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    print(f"wrote {args.out}: Foxglove layout for {scenario.name} (Layouts > Import from file)")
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
    from .ros.bag_dir import bag_root

    outdir = Path(args.out) if args.out else bag_root(args.bags[0]).parent / "attack"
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
    if controller not in _controller_choices(quantum_only=True):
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
        result = bench.bench_ros(ders_per_process=args.ders_per_process, scenario=args.scenario,
                                 plan_path=args.plan, t_end=args.t_end, executor=args.executor, compose=args.compose)
        print(f"{result['scenario']} with {result['controller']} as a ROS run: {result['ders']} DER nodes, "
              f"{result['processes']} processes (up to {result['ders_per_process']} DERs each) on "
              f"{result['hosts']} host(s), dt = {result['dt_s'] * 1e3:g} ms, {result['executor']} executor:")
        print(f"  step                : {result['step_s'] * 1e3:.2f} ms  (real-time factor {result['rtf']:.2f})")
        if "floor_step_s" in result:
            print(f"  floor (no compute)  : {result['floor_step_s'] * 1e3:.2f} ms  "
                  f"(ratio floor/step {result['ratio_to_floor']:.2f})")
        print(f"  messages per step   : {result['messages_per_step']:.0f} (recorded)")
        for label, key in (("CPU per step, run  ", "cpu_s_per_step"), ("CPU per step, floor", "floor_cpu_s_per_step")):
            if key in result:
                parts = ", ".join(f"{role} {v * 1e3:.2f} ms" for role, v in result[key].items())
                print(f"  {label} : {parts} (total {sum(result[key].values()) * 1e3:.2f} ms)")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


def _add_node_parsers(sub) -> None:
    """The processes of a ROS run; the launcher starts them, and they can be started by hand."""
    tail = ("Anything after --ros-args goes to ROS, e.g. --ros-args -p plan:=plan.yaml -p node:=der3, "
            "-p scenario:=three-node -p der_id:=3, or --ros-args --params-file f.yaml.")
    p = sub.add_parser("process", help="(ROS) one process of a run plan: its nodes on one executor",
                       description="Host every node the plan puts in process NAME (several DERs, say) on one "
                                   "executor, until the run is done or SIGINT/SIGTERM. " + tail)
    p.add_argument("--plan", required=True, help="the run plan (qsdc plan writes one)")
    p.add_argument("--name", required=True, help="the process, as the plan names it (e.g. ders1-4, plant)")
    p.add_argument("--out", metavar="DIR", help="the run's output folder (plant results, MCAP files)")
    p.set_defaults(func=cmd_node)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--plan", help="the run plan this node belongs to (qsdc plan writes one)")
    common.add_argument("--node", help="the node's name in the plan (default: the role, or der<ID>)")
    common.add_argument("--scenario", help="without a plan: scenario name or .yaml path (der and plant only)")
    common.add_argument("--controller", choices=_controller_choices(),
                        help="without a plan: the controller (default: the scenario's first)")
    common.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="without a plan: as for "
                                                                                        "qsdc run")
    common.add_argument("--out", metavar="DIR", help="the run's output folder (plant results, MCAP files)")
    for name, what in (("der", "one DER node: its controller and quantum register"),
                       ("plant", "the plant node: model, events, lockstep, /clock; writes the run's outputs"),
                       ("eavesdropper", "taps the plan's channel links and records them to the bag DIR/eve"),
                       ("recorder", "records measurements, commands, plant state, /clock, /diagnostics to DIR/run"),
                       ("forger", "false data injection on the link the plan names: forged or replayed packets")):
        p = sub.add_parser(name, parents=[common], help=f"(ROS) {what}",
                           description=f"{what[0].upper()}{what[1:]}. Without a plan, a DER or the plant uses the "
                                       "scenario's minimal plan (no eavesdropper, no recorder). " + tail)
        if name == "der":
            p.add_argument("--der-id", type=int, help="without a plan, or to pick der<ID> in it: the 1-based DER id")
        p.set_defaults(func=cmd_node)


def _controller_choices(quantum_only: bool = False) -> list[str]:
    from .control.registry import names, quantum_names

    return list(quantum_names() if quantum_only else names())


def _add_plan_options(p) -> None:
    """The options that shape a ROS run plan (``qsdc plan`` and ``qsdc run --engine ros``)."""
    p.add_argument("--ders-per-process", type=int, default=1, metavar="N",
                   help="ros: DER nodes composed into one process (default 1: a process per DER; 15: one for all)")
    p.add_argument("--compose", action="append", metavar="NAME=NODES",
                   help="ros: one process NAME for NODES, e.g. lockstep=plant,der1-15 (repeatable); the rest as "
                        "--ders-per-process says")
    p.add_argument("--executor", choices=["events", "single"], default="events",
                   help="ros: rclpy executor of every process (default events)")
    p.add_argument("--no-eavesdropper", action="store_true", help="ros: do not tap the links")
    p.add_argument("--no-recorder", action="store_true", help="ros: no run recorder (the bag DIR/run)")
    p.add_argument("--links", help="ros: links the eavesdropper taps, e.g. 1-2,3>4 (default all)")
    p.add_argument("--realtime", action="store_true", help="ros: pace the steps to the wall clock")
    p.add_argument("--timeout", type=float, default=2.0,
                   help="ros: s a DER may take to answer a step before it counts as disconnected (default 2)")
    p.add_argument("--keystore", help="ros: authenticate channel packets with this keystore (qsdc keystore)")
    p.add_argument("--attack", help="ros: false data injection, forge:I>J[:PHASE] or replay:I>J[:LAG]")
    p.add_argument("--intercept-resend", action="store_true",
                   help="ros: the eavesdropper measures every copy and forwards the collapsed states")
    p.add_argument("--foxglove", nargs="?", const="8765", metavar="[HOST:]PORT",
                   help="ros: serve the run live to Foxglove over WebSocket (default port 8765 on 127.0.0.1; "
                        "0.0.0.0:PORT for other machines): what the recorder records, as it records it")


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
               "  qsdc attack runs/ac/eve\n  qsdc plot runs/ac/run\n  qsdc bench quantum --json bench.json",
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
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", help="a name from `qsdc scenarios` or a .yaml path")
    p.add_argument("--plan", help="run this plan (qsdc plan writes one) as a ROS run on this host")
    p.add_argument("--controller", choices=_controller_choices(),
                   help="secondary controller (default: the scenario's first); see `qsdc scenarios` for which apply")
    p.add_argument("--seed", type=int, help="seed (same as --set seed=N)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-CONTROLLER[-ros])")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a setting; repeatable")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.add_argument("--engine", choices=["inproc", "ros"], default="inproc",
                   help="inproc (default): one process; ros: a ROS 2 network of processes (see --ders-per-process)")
    _add_plan_options(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser(
        "plan", help="write the run plan of a ROS run: nodes, processes, hosts, topics",
        description="Write the run plan of SCENARIO as a ROS run: every node (DERs, plant, eavesdropper, recorder, "
                    "forger), the process and host it lives in, every topic with its writers, readers and QoS, the "
                    "ROS domain and discovery, the run id. Edit it (e.g. regroup the processes) and run it with "
                    "`qsdc run --plan FILE`.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--controller", choices=_controller_choices(), help="default: the scenario's first")
    p.add_argument("--seed", type=int, help="seed (same as --set seed=N)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a setting; repeatable")
    p.add_argument("--out", metavar="FILE", help="plan file to write (default: print it)")
    _add_plan_options(p)
    p.add_argument("--host", action="append", metavar="NAME[@ADDRESS]=NODES",
                   help="put NODES (e.g. plant,recorder or der1-8,eavesdropper) on host NAME; repeatable; nodes "
                        "not named go to the first host (default: one host, 'local')")
    p.add_argument("--discovery", metavar="MODE", help="localhost, subnet or peers:ADDR;ADDR (default: localhost "
                                                       "for one host, subnet for several)")
    p.add_argument("--domain-id", type=int, metavar="N",
                   help="ROS domain of the run (0-101; default: a free one at run time for one host, a random "
                        "one written into the plan for several)")
    p.add_argument("--output", metavar="DIR", help="the run's output folder every host writes to by default")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("host", help="start one host's share of a run plan; stop when the run is done",
                       description="Start exactly the processes the plan puts on host NAME (composition as "
                                   "planned) in the plan's ROS domain and discovery, and stop them in stages when "
                                   "the plant announces the end of the run. Exit 0 when the run completed with "
                                   "every node; 1 when it failed, nodes never became ready or were lost (one line "
                                   "says which nodes of which host), or the plant's host fell silent.")
    p.add_argument("--plan", required=True, help="the run plan (qsdc plan ... --host ... writes one)")
    p.add_argument("--name", required=True, help="this host's name in the plan")
    p.add_argument("--out", metavar="DIR", help="output folder of this host (default: the plan's output)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_host)

    p = sub.add_parser("collect", help="bring the output folders of a multi-host run together",
                       description="Copy the files of each host's output folder (summary, CSVs, plots, MCAPs, "
                                   "logs) into one folder, after checking they belong to the same run.")
    p.add_argument("dirs", nargs="+", metavar="DIR")
    p.add_argument("--out", required=True, metavar="DIR")
    p.set_defaults(func=cmd_collect)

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
                       description="Republish the messages of BAG (a bag directory such as DIR/run, or an MCAP "
                                   "file) into the current ROS domain (ROS_DOMAIN_ID) with their original relative "
                                   "timing.")
    p.add_argument("bag", metavar="BAG", help="a bag directory or an .mcap file")
    p.add_argument("--rate", type=float, default=1.0, help="speed factor; 0 = as fast as possible (default 1)")
    p.add_argument("--topics", nargs="+", help="only these topics")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("attack", help="run the eavesdropping attacks on recorded channel traffic",
                       description="Attack the channel links of eavesdropper recordings (DIR/eve): the paper's "
                                   "one-axis attacker, a tomographic (sigma_x and sigma_y) attacker and a "
                                   "sliding-window tracking attacker; each copy is measured once. True phases for "
                                   "scoring come from the run recording (DIR/run) beside each. DAPI links are simply "
                                   "read.")
    p.add_argument("bags", nargs="+", metavar="BAG", help="one or more eavesdropper recordings, bag directories or "
                                                         ".mcap files (one mode each)")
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
    p.add_argument("--controller", choices=_controller_choices(quantum_only=True))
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
                                   "recorder's recording (the bag directory DIR/run, or its .mcap file).")
    p.add_argument("bag", metavar="BAG", help="the run recorder's bag directory (DIR/run) or an .mcap file")
    p.add_argument("--out", metavar="DIR", help="output folder (default: BAG-plot beside BAG)")
    p.set_defaults(func=cmd_plot)

    p = sub.add_parser("health", help="summarise what every node of a ROS run reported on /diagnostics",
                       description="Read the /diagnostics statuses a ROS run recorded (every node publishes one a "
                                   "second: OK, WARN or ERROR and why) and print, per node, where it ran, its worst "
                                   "and its final level, its last status and its first problem. Exit status 0 when "
                                   "every node ended OK or WARN, 1 when one ended in ERROR, fell silent (STALE) or "
                                   "never reported.")
    p.add_argument("run", metavar="RUN", help="a run's output folder, its recorder's bag (DIR/run) or an .mcap file")
    p.set_defaults(func=cmd_health)

    p = sub.add_parser("layout", help="write a Foxglove layout for a scenario's runs (recorded or live)",
                       description="Write a Foxglove layout (the format the app imports: Layouts > Import from file) "
                                   "with plots of every DER's frequency f_i, sharing n_i P_i and phase phi_i, the "
                                   "Bloch vector of one DER, and the diagnostics summary and detail panels. It reads "
                                   "the topics of the run recorder, so it shows a recording (DIR/run) and a live "
                                   "run (--foxglove) alike. foxglove/qsdc-layout.json is this for ac-step-load.")
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", default="ac-step-load",
                   help="its DERs are plotted (default ac-step-load)")
    p.add_argument("--bloch-der", type=int, metavar="ID",
                   help="the DER whose Bloch vector is plotted (default the first)")
    p.add_argument("--out", metavar="FILE", help="layout file to write (default: print it)")
    p.set_defaults(func=cmd_layout, set=None, seed=None)

    p = sub.add_parser("bench", help="measure speed (not a test)",
                       description="quantum: one step of a 4-qubit local register, fast path vs qutip.mesolve.\n"
                                   "grid: 60 s of ac-step-load with QSDC in process; wall time and real-time factor.\n"
                                   "ros: a ROS run (default 15-DER ac-step-load, QSDC, eavesdropper and recorder,\n"
                                   "     --ders-per-process N) against its floor: the same plan with the registry's\n"
                                   "     'floor' controller (same nodes and messages, no DER computation).",
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("what", choices=["quantum", "grid", "ros"])
    p.add_argument("--executor", choices=["events", "single"], default="events", help="ros: executor of the nodes")
    p.add_argument("--ders-per-process", type=int, default=1, metavar="N",
                   help="ros: DER nodes composed into one process (default 1; 15 puts all of ac-step-load's in one)")
    p.add_argument("--compose", action="append", metavar="NAME=NODES",
                   help="ros: one process for NODES, e.g. lockstep=plant,der1-15 (as qsdc plan --compose)")
    p.add_argument("--scenario", default="ac-step-load", help="ros: the scenario (default ac-step-load)")
    p.add_argument("--plan", help="ros: measure this plan file instead (its t_end is replaced by --t-end)")
    p.add_argument("--t-end", type=float, default=10.0, help="ros: simulated seconds per run (default 10)")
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
