"""The ``qsdc`` command line."""

from __future__ import annotations

import argparse
import functools
import json
import math
import sys
import warnings
from pathlib import Path

from . import __version__
from .ros.nodes.command import ABOUT as NODE_COMMANDS
from .ros.nodes.command import add_arguments as add_node_arguments
from .ros.nodes.command import description as node_description
from .ros.nodes.command import resolve_or_say
from .scenario.errors import one_line

EXIT_USAGE = 2


def _usage_error(what) -> int:
    """Print ``qsdc: error: WHAT`` as one line on stderr; returns :data:`EXIT_USAGE`."""
    print(f"qsdc: error: {one_line(what)}", file=sys.stderr)
    return EXIT_USAGE


_python_show_warning = warnings.showwarning


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """qsdc's own warnings (what of a recording could not be read, say) as one line ``qsdc: warning: ...``;
    every other warning as Python shows it."""
    if category.__module__.startswith("qsdc_ros."):
        print(f"qsdc: warning: {one_line(message)}", file=sys.stderr if file is None else file)
    else:
        _python_show_warning(message, category, filename, lineno, file, line)


class UsageError(Exception):
    """A command line argparse refuses; ``main`` prints it on one line and returns :data:`EXIT_USAGE`."""


class _Parser(argparse.ArgumentParser):
    """argparse, but a bad command line is one line on stderr (the usage is in ``--help``), not a usage block."""

    def error(self, message: str):
        raise UsageError(one_line(f"{self.prog}: error: {message} (see {self.prog} --help)"))


def _whole(low: int, high: int | None = None):
    """An argparse ``type``: a whole number in [``low``, ``high``]; a usage error (status 2) saying so otherwise."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or value < low or (high is not None and value > high):
            bound = f"from {low} to {high}" if high is not None else f">= {low}"
            raise argparse.ArgumentTypeError(f"expected a whole number {bound}, got {text!r}")
        return value
    return parse


def _real(low: float | None = None, high: float | None = None, *, above: float | None = None,
          below: float | None = None):
    """An argparse ``type``: a finite number >= ``low``, <= ``high``, > ``above``, < ``below`` (those given)."""
    bounds = [f"{op} {v:g}" for op, v in ((">=", low), ("<=", high), (">", above), ("<", below)) if v is not None]

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and (low is None or value >= low) and (high is None or value <= high)
                and (above is None or value > above) and (below is None or value < below)):
            raise argparse.ArgumentTypeError(f"expected a number {' and '.join(bounds)}, got {text!r}"
                                             if bounds else f"expected a finite number, got {text!r}")
        return value
    return parse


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


def _has_links(scenario) -> bool:
    """True for a scenario of DERs on a communication graph (every model but eve-single-qubit's)."""
    return scenario.model in ("phase", "ac", "dc")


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
        return _run_plan(args, _checked_plan(args.plan))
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
    _print_refusals(getattr(result, "warnings", []))
    _print_alarms(getattr(result, "alarms", []))
    print("metrics: " + json.dumps(_headline(result.summary()["metrics"])))
    return 0


def _print_refusals(warnings) -> None:
    """The run's notes on links refused by their BB84 exchange (``link I>J refused: why``)."""
    for line in warnings:
        if line.startswith("link ") and " refused: " in line:
            print(line)


def _print_alarms(alarms) -> None:
    for a in alarms:
        print(f"alarm: DER {a['der']} stopped using link {a['link']} at t = {a['t']:.2f} s "
              f"({a['failures']} of {a['checks']} checked copies failed)")


#: options of qsdc run that shape a plan, with their defaults (refused together with --plan)
PLAN_SHAPING = {"controller": None, "seed": None, "set": None, "ders_per_process": 1, "compose": None,
                "executor": "events", "no_eavesdropper": False, "no_recorder": False, "links": None,
                "realtime": False, "timeout": 2.0, "startup_timeout": 120.0, "keystore": None, "attack": None,
                "intercept_resend": False, "attacker": "measure", "intercept_links": None, "fraction": 1.0,
                "foxglove": None}


def _plan_from_args(args):
    """The run plan the ``qsdc plan`` / ``qsdc run --engine ros`` options describe (PlanError if they do not fit)."""
    from .plan import build_plan

    settings = _parse_sets(args.set)
    if args.seed is not None:
        settings["seed"] = str(args.seed)
    return build_plan(args.scenario, args.controller, settings, ders_per_process=args.ders_per_process,
                      eavesdropper=not args.no_eavesdropper, links=args.links, recorder=not args.no_recorder,
                      attack=args.attack, intercept_resend=args.intercept_resend, attacker=args.attacker,
                      intercept_links=args.intercept_links, fraction=args.fraction, keystore=args.keystore,
                      executor=args.executor, realtime=args.realtime, timeout=args.timeout, compose=args.compose,
                      startup_timeout=args.startup_timeout,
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
    from .ros.launch.launcher import LaunchError, run_ros

    label = f"{plan.scenario}-{plan.controller}-ros"
    outdir = Path(args.out) if args.out else Path(plan.output) if plan.output else Path("runs") / Path(label).name
    ders = len(plan.ders())
    shape = f"{ders} DERs in {sum(1 for p in plan.processes if all(n.startswith('der') for n in plan.process(p).nodes))} " \
            f"processes"
    progress = None if args.quiet else Progress(f"{Path(plan.scenario).stem} {plan.controller} (ros, {shape})")
    live = [n.foxglove for n in plan.by_role("recorder") if n.foxglove]
    if live:
        from .ros.live.live_view import check_address

        try:
            check_address(live[0])
        except ValueError as exc:
            return _usage_error(exc)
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
    for name in ("plan.yaml", "summary.json", "trajectories.csv", "keys.json", "eve", "run"):
        if (outdir / name).exists():
            print(f"  {outdir / name}")
    _print_refusals(summary["warnings"])
    _print_alarms(summary["alarms"])
    print("metrics: " + json.dumps(_headline(summary["metrics"])))
    return 0


def _checked_plan(path):
    """The plan file ``path``, checked in itself and against its scenario before any process starts (PlanError)."""
    from .plan import check_plan, load_plan

    plan = load_plan(path)
    check_plan(plan)
    return plan


def cmd_host(args) -> int:
    from .ros.launch.launcher import LaunchError, run_ros

    plan = _checked_plan(args.plan)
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
    return 0 if end.status == "complete" else 130


def cmd_collect(args) -> int:
    from .ros.tools.collect import collect

    try:
        files = collect([Path(d) for d in args.dirs], Path(args.out))
    except ValueError as exc:
        return _usage_error(exc)
    except OSError as exc:
        return _usage_error(f"{exc.filename}: cannot copy: {exc.strerror}")
    print(f"collected {len(files)} files into {args.out}/ (qsdc plot {args.out}/run, "
          f"qsdc attack {args.out}/eve)")
    return 0


def cmd_node(args, ros_args) -> int:
    command = resolve_or_say(args.command, args, ros_args, f"qsdc {args.command}")  # no rclpy before this
    if command is None:
        return EXIT_USAGE
    from .ros.nodes.process import host_command

    return host_command(command)


def cmd_replay(args) -> int:
    from .ros.tools.replay import replay

    topics = [t for item in args.topics or [] for t in item.split(",") if t]
    try:
        counts = replay(args.bag, args.rate, topics or None, progress=None if args.quiet else Progress("replay"))
    except (ValueError, FileNotFoundError) as exc:
        return _usage_error(exc)
    print(f"replayed {sum(counts.values())} messages on {len(counts)} topics from {args.bag}")
    return 0


def cmd_plot(args) -> int:
    from .ros.tools.replot import NotARunRecording, result_from_recording

    try:
        result = result_from_recording(args.bag)
    except (NotARunRecording, ValueError, OSError, KeyError) as exc:  # ValueError: not an MCAP file
        return _usage_error(exc)
    from .ros.recording.bag_dir import bag_root

    root = bag_root(args.bag)
    outdir = Path(args.out) if args.out else root.with_name(f"{root.name.removesuffix('.mcap')}-plot")
    files = result.write(outdir) + result.plot(outdir)
    print(f"redrew {result.scenario.name} ({result.controller}) from {args.bag}: {len(files)} files in {outdir}/")
    print("metrics: " + json.dumps(_headline(result.metrics)))
    return 0


def cmd_health(args) -> int:
    from .ros.tools.health import NoDiagnostics, read_health, report

    try:
        nodes, missing = read_health(args.run)
    except (NoDiagnostics, ValueError, OSError) as exc:  # ValueError: not an MCAP file or bag
        return _usage_error(exc)
    text, healthy = report(nodes, missing)
    print(text)
    return 0 if healthy else 1


def cmd_layout(args) -> int:
    from .engine.factory import der_ids
    from .ros.live.foxglove_layout import layout_text

    scenario = _load_scenario(args)
    if not _has_links(scenario):
        return _usage_error(f"{scenario.name} has no DERs and no ROS run to show")
    try:
        text = layout_text(der_ids(scenario), args.bloch_der)
    except ValueError as exc:
        return _usage_error(f"--bloch-der: {exc}")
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
    from .ros.launch.launcher import LaunchError

    try:
        return demo.ros_demo(outdir, lambda label: None if args.quiet else Progress(label))
    except LaunchError as exc:
        print(f"qsdc: error: {exc}", file=sys.stderr)
        return 1


def cmd_attack(args) -> int:
    if args.inproc:
        return _attack_inproc(args)
    if not args.bags:
        print("qsdc: error: give eve.mcap recordings, or --inproc SCENARIO", file=sys.stderr)
        return EXIT_USAGE
    from .ros.tools.attack_io import NotAnEavesdropperRecording, attack_recordings, write_report

    try:
        report, notes = attack_recordings(args.bags, args.links, args.copies, args.window, args.seed)
    except (NotAnEavesdropperRecording, FileNotFoundError, ValueError) as exc:
        return _usage_error(exc)
    from .ros.recording.bag_dir import bag_root

    outdir = Path(args.out) if args.out else bag_root(args.bags[0]).parent / "attack"
    files = write_report(report, outdir, notes)
    print(report.markdown())
    for note in notes:
        print(f"note: {note}")
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def _attack_inproc(args) -> int:
    from .engine.factory import check_controller, communication_edges
    from .scenario import load_scenario
    from .scenario.graph import parse_links
    from .security.attacks import write_attack_report
    from .security.capture import attack_inproc

    scenario = load_scenario(args.inproc, _parse_sets(args.set))
    if not _has_links(scenario):
        return _usage_error(f"--inproc: {scenario.name} has no links to attack")
    controller = args.controller or scenario.controllers[0]
    check_controller(scenario, controller)
    if controller not in _controller_choices(quantum_only=True):
        return _usage_error(f"--inproc attacks quantum links; {controller} has none")
    try:
        links = parse_links(args.links, communication_edges(scenario))
    except ValueError as exc:
        return _usage_error(f"--links: {exc}")
    report, _ = attack_inproc(scenario, controller, links, args.copies, args.window, args.seed)
    outdir = Path(args.out) if args.out else Path("runs") / f"{scenario.name}-{controller}-attack"
    notes = [f"traffic captured in process ({scenario.name}, {controller}, seed {scenario.settings['seed']})"]
    files = write_attack_report(report, outdir, notes)
    print(report.markdown())
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def cmd_keystore(args) -> int:
    from .engine.factory import communication_edges
    from .security.keystore import Keystore

    scenario = _load_scenario(args)
    if not _has_links(scenario):
        return _usage_error(f"{scenario.name} has no communication graph, so no links to make keys for")
    edges = communication_edges(scenario)
    Keystore.generate(edges).save(args.out)
    print(f"wrote {args.out}: {2 * len(edges)} link keys for {scenario.name} (keep it secret)")
    return 0


def cmd_intercept(args) -> int:
    from .control.registry import controller_kind
    from .engine import run_inproc
    from .engine.factory import check_controller, communication_edges
    from .scenario.graph import parse_links
    from .security.intercept_resend import ATTACKERS

    scenario = _load_scenario(args)
    if not _has_links(scenario):
        return _usage_error(f"{scenario.name} has no links to intercept")
    controller = args.controller or scenario.controllers[0]
    check_controller(scenario, controller)
    if controller not in _controller_choices(quantum_only=True):
        return _usage_error(f"intercept-resend needs a quantum controller, not {controller}")
    try:
        links = parse_links(args.links, communication_edges(scenario))
        eve = ATTACKERS[args.attacker](links, seed=scenario.settings["seed"], fraction=args.fraction)
    except ValueError as exc:
        return _usage_error(exc)
    def progress(label):
        return None if args.quiet else Progress(f"{scenario.name} {controller} {label}")

    exchange_eve = None
    if controller_kind(controller).keyed and scenario.settings["link_keys"] == "bb84":
        from .security.intercept_resend import Bb84InterceptResend

        exchange_eve = Bb84InterceptResend(links, seed=scenario.settings["seed"])
    clean = run_inproc(scenario, controller, progress("clean"))
    attacked = run_inproc(scenario, controller, progress(f"with Eve ({args.attacker})"), channel=eve,
                          key_exchange_eve=exchange_eve)
    outdir = Path(args.out) if args.out else Path("runs") / f"{scenario.name}-{controller}-intercept"
    attacked.write(outdir)
    attacked.plot(outdir)
    clean.write(outdir / "clean")
    detection = eve.summary(scenario.n_steps)
    keys = [k for k in ("final_freq_dev_hz", "final_sharing_spread", "final_voltage_dev", "final_phase_error")
            if k in clean.metrics]
    table = {"metrics": {k: {"clean": clean.metrics[k], "intercept-resend": attacked.metrics[k]} for k in keys},
             "attack": detection, "alarms": attacked.alarms,
             "links": "all" if links is None else [f"{i}>{j}" for i, j in links]}
    (outdir / "intercept.json").write_text(json.dumps(table, indent=2) + "\n")
    print(f"| metric | clean | intercept-resend ({args.attacker}) |\n|---|---|---|")
    for k in keys:
        print(f"| {k} | {clean.metrics[k]:.4g} | {attacked.metrics[k]:.4g} |")
    print(f"\nEve ({args.attacker}) intercepted {detection['pairs_intercepted']} pairs "
          f"({args.fraction:g} of the packets on {table['links'] if links else 'every link'}).")
    _print_refusals(attacked.warnings)
    if attacked.alarms:
        _print_alarms(attacked.alarms)
    elif scenario.settings["check_fraction"]:
        print("no alarm: the check pairs did not reveal her")
    else:
        print("no alarm: no check pairs (run with --controller qsdc-keyed --set check_fraction=0.1)")
    print(f"wrote {outdir}/summary.json (the attacked run, with its alarms), {outdir}/intercept.json, "
          f"plots, and the clean run in {outdir}/clean/")
    return 0


def cmd_keys(args) -> int:
    from .engine.factory import communication_edges
    from .scenario.graph import parse_links
    from .security.intercept_resend import Bb84InterceptResend
    from .security.key_exchange import exchange_keys
    from .security.keystore import Keystore

    scenario = _load_scenario(args)
    if not _has_links(scenario):
        return _usage_error(f"{scenario.name} has no communication graph, so no links to make keys for")
    try:
        attacked = parse_links(args.intercept_resend, communication_edges(scenario)) if args.intercept_resend \
            else None
    except ValueError as exc:
        return _usage_error(f"--intercept-resend: {exc}")
    eve = Bb84InterceptResend(attacked, seed=scenario.settings["seed"]) if attacked else None
    keystore = Keystore.load(args.keystore) if args.keystore else None
    progress = None if args.quiet else Progress(f"{scenario.name} BB84")
    report = exchange_keys(scenario, eve, keystore, progress)
    outdir = Path(args.out)
    outdir.mkdir(parents=True, exist_ok=True)
    (outdir / "keys.json").write_text(json.dumps(report.as_json(), indent=2) + "\n")
    print(report.table())
    for name, r in report.results.items():
        if r.status != "ok":
            print(f"link {name} refuses to start: {r.reason}")
    ok = sum(r.status == "ok" for r in report.results.values())
    print(f"{ok} of {len(report.results)} links have a key; wrote {outdir / 'keys.json'} (no key material in it)")
    return 0


def cmd_detect(args) -> int:
    from .plots.detection import plot_detection
    from .scenario.quantities import QuantityError, parse_quantity
    from .security.detection import detection_report

    try:
        fractions = [float(x) for x in args.fractions.split(",") if x.strip()]
        dt = parse_quantity(args.dt, "time", bare_ok=True)
        if not fractions or not all(0.0 < f < 1.0 for f in fractions):
            raise ValueError(f"check fractions must lie in (0, 1), got {args.fractions!r}")
        if not 0.0 <= args.noise < 1.0 or dt <= 0:
            raise ValueError("--noise must lie in [0, 1) and --dt be > 0")
    except (ValueError, QuantityError) as exc:
        return _usage_error(exc)
    progress = None if args.quiet else Progress("detect")
    report = detection_report(fractions, args.noise, dt, args.trials, args.hours, args.pairs, args.seed, progress)
    outdir = Path(args.out)
    outdir.mkdir(parents=True, exist_ok=True)
    (outdir / "detect.md").write_text(report.markdown())
    rows = [{**r, "delay_s": {a: {k: v for k, v in d.items() if k != "times"} for a, d in r["delay_s"].items()}}
            for r in report.rows]
    (outdir / "detect.json").write_text(json.dumps({"channel_noise": report.channel_noise, "dt": report.dt,
                                                     "rows": rows, "failure_rates": report.failures},
                                                    indent=2) + "\n")
    files = plot_detection(report, outdir)
    print(report.markdown())
    print(f"wrote {outdir / 'detect.md'}, {outdir / 'detect.json'}, {', '.join(map(str, files))}")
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
    from .scenario import ScenarioError, load_scenario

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
    for size in sizes:  # every size before the first run: a bad one is named, not met after hours
        try:
            load_scenario(args.scenario, {**overrides, setting: str(size)})
        except ScenarioError as exc:
            if exc.source == "--set" and exc.key == setting:
                return _usage_error(f"--sizes: {size}: {exc.problem}")
            raise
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


def _load_plan_quietly(path):
    from .plan import load_plan

    return load_plan(path)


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
    elif args.what == "ros" and args.plan and len(_load_plan_quietly(args.plan).hosts) > 1:
        result = bench.bench_hosts(args.plan, args.t_end, args.delay, args.loss)
        print(f"{args.plan}: {result['hosts']} hosts emulated in network namespaces, {result['processes']} processes, "
              f"{result['delay_ms']:g} ms and {result['loss']:.1%} loss between every two hosts:")
        print(f"  step                : {result['step_s'] * 1e3:.2f} ms  (real-time factor {result['rtf']:.2f}); "
              f"{result['disconnects']} 'did not answer' events; {result['wall_s']:.1f} s in all with start-up")
        parts = ", ".join(f"{role} {v * 1e3:.2f} ms" for role, v in result["cpu_s_per_step"].items())
        print(f"  CPU per step (start-up included): {parts}")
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
        print("  ROS, composed, eavesdropper and recorder on: " + "; ".join(
            f"M = {m} ({r['ders']} DERs, {r['processes']} processes): RTF {r['rtf']:.2f}"
            for m, r in result["ros"].items()))
    elif args.what == "memory" and args.ros:
        result = bench.bench_memory_ros(args.scenario if args.scenario != "ac-step-load" else "ac-plug-and-play",
                                        args.t_end if args.t_end_given else 300.0, max(args.ders_per_process, 1),
                                        progress=Progress("bench memory --ros"))
        print(f"{result['scenario']} as a ROS run, {result['t_end_s']:g} s simulated in {result['wall_s']:.0f} s, "
              f"resident memory of every process from 5 % of the steps to the end:")
        for name, r in result["processes"].items():
            print(f"  {name:<14} {r['start_mb']:7.1f} MB -> {r['end_mb']:7.1f} MB (largest {r['max_mb']:.1f}): "
                  f"{r['growth_mb']:+.1f} MB")
        for name, r in result["recorded"].items():
            print(f"  {name}: {r['messages']} messages, {'complete' if r['complete'] else 'NOT closed'}")
        p = result["packets"]
        print(f"  channel packets: the {p['ders_reporting']} DERs published {p['published']}, the eavesdropper "
              f"recorded {p['recorded']}" + ("" if p["published"] == p["recorded"] else "  <- NOT equal"))
        print(f"  'did not answer' events of the plant: {result['disconnects']}")
    elif args.what == "netns":
        result = bench.bench_netns()
        plain, shaped = result["plain_rtt_ms"], result["shaped_rtt_ms"]
        print(f"emulated hosts (network namespaces, a relay of {result['delay_ms']:g} ms each way on one link):")
        print(f"  round trip, plain link  : median {plain['median']:.3f} ms, p99 {plain['p99']:.3f} ms")
        print(f"  round trip, relay       : median {shaped['median']:.3f} ms, p99 {shaped['p99']:.3f} ms "
              f"({result['added_ms']:+.3f} ms over 2 x the delay)")
        for rate, r in result["relay"].items():
            print(f"  relay at {rate:>7} frames/s: sent {r['sent']}, received {r['received']}, lost {r['lost']}, "
                  f"{r['cpu_us_per_frame']:.1f} us of relay CPU per frame")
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
    for name, what in NODE_COMMANDS.items():
        p = sub.add_parser(name, help=f"(ROS) {what}", description=node_description(name))
        add_node_arguments(p, name)
        p.set_defaults(func=cmd_node)


def _controller_choices(quantum_only: bool = False) -> list[str]:
    from .control.registry import names, quantum_names

    return list(quantum_names() if quantum_only else names())


def _add_plan_options(p) -> None:
    """The options that shape a ROS run plan (``qsdc plan`` and ``qsdc run --engine ros``)."""
    p.add_argument("--ders-per-process", type=_whole(1), default=1, metavar="N",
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
    p.add_argument("--timeout", type=_real(above=0), default=2.0,
                   help="ros: s a DER may take to answer a step before it counts as disconnected (default 2)")
    p.add_argument("--startup-timeout", type=_real(above=0), default=120.0, metavar="S",
                   help="ros: s the plant waits for every node to be ready before it gives up (default 120)")
    p.add_argument("--keystore", help="ros: authenticate channel packets with this keystore (qsdc keystore)")
    p.add_argument("--attack", help="ros: false data injection, forge:I>J[:PHASE] or replay:I>J[:LAG]")
    p.add_argument("--intercept-resend", action="store_true",
                   help="ros: the eavesdropper forwards every packet, measured and resent on the attacked links "
                        "(with --set link_keys=bb84 also their BB84 qubits, each measured in a random basis)")
    p.add_argument("--attacker", choices=["measure", "estimate"], default="measure",
                   help="ros, --intercept-resend: one measurement per twin, or the optimal two-copy estimate "
                        "resent as identical twins (default measure)")
    p.add_argument("--intercept-links", metavar="LINKS", help="ros, --intercept-resend: the attacked links "
                                                              "(default all)")
    p.add_argument("--fraction", type=_real(above=0, high=1), default=1.0, metavar="Q",
                   help="ros, --intercept-resend: share of those links' packets she takes (default 1)")
    p.add_argument("--foxglove", nargs="?", const="8765", metavar="[HOST:]PORT",
                   help="ros: serve the run live to Foxglove over WebSocket (default port 8765 on 127.0.0.1; "
                        "0.0.0.0:PORT for other machines): what the recorder records, as it records it")


@functools.lru_cache(maxsize=1)
def build_parser() -> argparse.ArgumentParser:
    """The parser of the ``qsdc`` command line (built once per process: it takes ~30 ms, and parsing leaves it
    unchanged)."""
    from .scenario.loader import COMMON_SETTINGS, SETTING_DEFAULTS

    parser = _Parser(
        prog="qsdc",
        description="Quantum-secure distributed control (QSDC) of microgrids: run the paper's scenarios in "
                    "process or as a multi-process ROS 2 network, record what an eavesdropper sees, replay and "
                    "attack the recordings, compare controllers, benchmark.",
        epilog="Examples:\n  qsdc scenarios\n  qsdc run three-node\n  qsdc run two-node-mixed --controller qdc\n"
               "  qsdc run three-node --set t_end=20 --set dt='5 ms'\n"
               "  qsdc compare ac-step-load --controllers qsdc,dapi,none\n"
               "  qsdc run ac-step-load --engine ros --out runs/ac\n"
               "  qsdc attack runs/ac/eve\n  qsdc plot runs/ac/run\n  qsdc bench quantum --json bench.json\n"
               "  qsdc intercept ac-step-load --controller qsdc-keyed --links 1>2 --set check_fraction=0.1\n"
               "  qsdc keys ac-step-load --intercept-resend 1>2 --out runs/keys\n  qsdc detect",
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
               + "".join(f"  {name:<15}{spec[1]}" + (f" (default {SETTING_DEFAULTS[name]})" if name in SETTING_DEFAULTS
                                                       else "") + "\n" for name, spec in COMMON_SETTINGS.items()) +
               "eve-single-qubit takes: phase (rad), shots, trials, seed.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", help="a name from `qsdc scenarios` or a .yaml path")
    p.add_argument("--plan", help="run this plan (qsdc plan writes one) as a ROS run on this host")
    p.add_argument("--controller", choices=_controller_choices(),
                   help="secondary controller (default: the scenario's first); see `qsdc scenarios` for which apply")
    p.add_argument("--seed", type=_whole(0), help="seed (same as --set seed=N)")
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
    p.add_argument("--seed", type=_whole(0), help="seed (same as --set seed=N)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a setting; repeatable")
    p.add_argument("--out", metavar="FILE", help="plan file to write (default: print it)")
    _add_plan_options(p)
    p.add_argument("--host", action="append", metavar="NAME[@ADDRESS]=NODES",
                   help="put NODES (e.g. plant,recorder or der1-8,eavesdropper) on host NAME; repeatable; nodes "
                        "not named go to the first host (default: one host, 'local')")
    p.add_argument("--discovery", metavar="MODE", help="localhost, subnet or peers:ADDR;ADDR (default: localhost "
                                                       "for one host, subnet for several)")
    p.add_argument("--domain-id", type=_whole(0, 101), metavar="N",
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
    p.add_argument("--seed", type=_whole(0), help="seed (same as --set seed=N)")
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
    p.add_argument("--seed", type=_whole(0), help="seed (same as --set seed=N)")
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
                       description="Republish the messages of BAG (a bag directory such as DIR/run, or an MCAP "
                                   "file) into the current ROS domain (ROS_DOMAIN_ID) with their original relative "
                                   "timing.")
    p.add_argument("bag", metavar="BAG", help="a bag directory or an .mcap file")
    p.add_argument("--rate", type=_real(low=0), default=1.0, help="speed factor; 0 = as fast as possible (default 1)")
    p.add_argument("--topics", nargs="+", help="only these topics")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("attack", help="run the eavesdropping attacks on recorded channel traffic",
                       description="Attack the channel links of eavesdropper recordings (DIR/eve): the paper's "
                                   "one-axis attacker, a tomographic (sigma_x and sigma_y) attacker and a "
                                   "sliding-window tracking attacker; each copy is measured once. True phases for "
                                   "scoring come from the run recording (DIR/run) beside each. DAPI links are simply "
                                   "read.")
    p.add_argument("bags", nargs="*", metavar="BAG", help="one or more eavesdropper recordings, bag directories or "
                                                         ".mcap files (one mode each)")
    p.add_argument("--inproc", metavar="SCENARIO",
                   help="instead of recordings: run SCENARIO in process, capture its channel traffic, attack that")
    p.add_argument("--controller", choices=_controller_choices(quantum_only=True), help="--inproc: the controller")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="--inproc: override a setting")
    p.add_argument("--links", help="only these links, e.g. 1-2,3>4 (default all)")
    p.add_argument("--copies", type=_whole(1), default=2000,
                   help="copies per link for the headline numbers (default 2000)")
    p.add_argument("--window", type=_whole(1), default=200,
                   help="copies per window of the tracking attacker (default 200)")
    p.add_argument("--seed", type=_whole(0), default=0, help="seed of the simulated measurement outcomes")
    p.add_argument("--out", metavar="DIR", help="output folder (default: attack/ beside the first BAG)")
    p.set_defaults(func=cmd_attack)

    p = sub.add_parser("intercept", help="intercept-resend in process: what it does to control, and the alarms",
                       description="Run SCENARIO in process twice, clean and with Eve on the chosen links: "
                                   "'measure' measures each copy once (sigma_x on the first twin, sigma_y on the "
                                   "second) and forwards the collapsed states; 'estimate' measures both copies "
                                   "with the optimal two-copy measurement and forwards two copies of her "
                                   "estimate (a swap test cannot see her). With --controller qsdc-keyed and "
                                   "--set check_fraction=F the receivers' check pairs and sequential tests "
                                   "catch her: DIR/summary.json (the attacked run) lists the alarms. With "
                                   "--set link_keys=bb84 she also intercept-resends the BB84 exchange of those "
                                   "links before the run (as qsdc keys --intercept-resend): they are refused.",
                       epilog="Example: qsdc intercept ac-step-load --controller qsdc-keyed --links 1>2 "
                              "--attacker estimate --set check_fraction=0.1")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--controller", choices=_controller_choices(quantum_only=True))
    p.add_argument("--links", help="links she sits on, e.g. 1-2,3>4 (default all)")
    p.add_argument("--fraction", type=_real(above=0, high=1), default=1.0,
                   help="share of those links' packets she takes (default 1)")
    p.add_argument("--attacker", choices=["measure", "estimate"], default="measure",
                   help="measure: collapse each copy (default); estimate: resend two copies of her best estimate")
    p.add_argument("--seed", type=_whole(0))
    p.add_argument("--set", action="append", metavar="KEY=VALUE")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-CONTROLLER-intercept)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_intercept)

    p = sub.add_parser("keys", help="BB84 key exchange on every link, alone: QBER, key lengths, refusals",
                       description="Run a BB84 exchange on every directed link of SCENARIO's communication graph "
                                   "in process (random bases from each side's seeded generator, sifting and "
                                   "error estimation over an authenticated classical exchange, abort above 11 % "
                                   "QBER, error correction, Toeplitz privacy amplification) and write "
                                   "DIR/keys.json: per link qber, sifted_bits, final_bits, status (ok or "
                                   "aborted). Exit status 0 either way; a link that refuses to start says why. "
                                   "A run with --controller qsdc-keyed --set link_keys=bb84 runs the same "
                                   "exchange first (with --engine ros over the DERs' channel topics) and writes "
                                   "its keys.json too.",
                       epilog="Example: qsdc keys ac-step-load --intercept-resend 1>2 --set channel_noise=0.01 "
                              "--out runs/keys")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--intercept-resend", metavar="LINKS",
                   help="Eve measures the exchange's qubits on these links (1-2,3>4 or all) in random bases")
    p.add_argument("--keystore", metavar="FILE",
                   help="pre-shared keys that authenticate the classical messages (default: derived from key_seed)")
    p.add_argument("--seed", type=_whole(0), help="seed (same as --set seed=N)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a setting (channel_noise, "
                                                                         "bb84_qubits, seed, ...)")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_keys)

    p = sub.add_parser("detect", help="check pairs: false alarms and detection delay against the check fraction",
                       description="For each check fraction f, one directed link through the DERs' own code "
                                   "(keyed pairs, check pairs, depolarizing noise, the receiver's CUSUM): false "
                                   "alarms in --hours honest link-hours and the exact rate, and the time to the "
                                   "alarm against both intercept-resend attackers over --trials runs, measured "
                                   "and exact; also the attackers' measured check failure rates against the "
                                   "bound 7/32. Writes DIR/detect.md, detect.json, detect.png.")
    p.add_argument("--fractions", default="0.02,0.05,0.1,0.2,0.5", help="check fractions (default 0.02,...,0.5)")
    p.add_argument("--noise", type=_real(low=0, below=1), default=0.01,
                   help="depolarizing probability per qubit (default 0.01)")
    p.add_argument("--dt", default="10 ms", help="control step (default 10 ms)")
    p.add_argument("--trials", type=_whole(1), default=200, help="attacked runs per f and attacker (default 200)")
    p.add_argument("--hours", type=_real(above=0), default=2.0, help="honest link-hours per f (default 2)")
    p.add_argument("--pairs", type=_whole(1), default=20000, help="check pairs for the failure rates (default 20000)")
    p.add_argument("--seed", type=_whole(0), default=0)
    p.add_argument("--out", default="runs/detect", metavar="DIR", help="output folder (default runs/detect)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_detect)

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
    p.add_argument("--bloch-der", type=_whole(1), metavar="ID",
                   help="the DER whose Bloch vector is plotted (default the first)")
    p.add_argument("--out", metavar="FILE", help="layout file to write (default: print it)")
    p.set_defaults(func=cmd_layout, set=None, seed=None)

    p = sub.add_parser("bench", help="measure speed (not a test)",
                       description="quantum: one step of a 4-qubit local register, fast path vs qutip.mesolve.\n"
                                   "grid: 60 s of ac-step-load with QSDC in process; wall time and real-time factor.\n"
                                   "ros: a ROS run (default 15-DER ac-step-load, QSDC, eavesdropper and recorder,\n"
                                   "     --ders-per-process N) against its floor: the same plan with the registry's\n"
                                   "     'floor' controller (same nodes and messages, no DER computation).\n"
                                   "scale: ac-ring in process at M = 5, 50, 500 (15, 150, 1500 DERs), each in a fresh\n"
                                   "     process: step time, real-time factor, set-up time, peak RSS, cost exponent.\n"
                                   "memory: a long in-process ac-ring run (default M = 500, 300 s simulated) in a\n"
                                   "     fresh process: resident memory sampled during the steps, and its peak.\n"
                                   "netns: the hosts tests' emulated network (root): round trips over a plain link\n"
                                   "     and a 5 ms relay, and the frames per second one relay forwards.",
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("what", choices=["quantum", "grid", "ros", "scale", "memory", "netns"])
    p.add_argument("--t-end", type=_real(above=0), help="ros: simulated seconds per run (default 10); scale: per size "
                                               "(default 10); memory: simulated seconds (default 300)")
    p.add_argument("--microgrids", type=_whole(3), default=500, help="memory: M of the ac-ring run (default 500)")
    p.add_argument("--ros", action="store_true",
                   help="memory: a long ROS run instead (default ac-plug-and-play, 300 s, all DERs in one process "
                        "unless --ders-per-process): every process's resident memory")
    p.add_argument("--executor", choices=["events", "single"], default="events", help="ros: executor of the nodes")
    p.add_argument("--ders-per-process", type=_whole(1), default=1, metavar="N",
                   help="ros: DER nodes composed into one process (default 1; 15 puts all of ac-step-load's in one)")
    p.add_argument("--compose", action="append", metavar="NAME=NODES",
                   help="ros: one process for NODES, e.g. lockstep=plant,der1-15 (as qsdc plan --compose)")
    p.add_argument("--scenario", default="ac-step-load", help="ros: the scenario (default ac-step-load)")
    p.add_argument("--plan", help="ros: measure this plan file instead (its t_end is replaced by --t-end); a plan "
                                  "over several hosts runs them in network namespaces on this machine (root)")
    p.add_argument("--delay", type=_real(low=0), default=0.0, metavar="MS",
                   help="ros, several hosts: one-way delay between every two hosts (ms)")
    p.add_argument("--loss", type=_real(low=0, high=1), default=0.0, metavar="P",
                   help="ros, several hosts: probability that a frame between two hosts is lost")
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
    try:
        args = parser.parse_args(argv)
    except UsageError as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_USAGE
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            if args.func is cmd_node:
                return cmd_node(args, ros_args)
            return args.func(args)
    except (ScenarioError, UnsupportedController, StepTooLargeError) as exc:
        return _usage_error(exc)
    except OSError as exc:  # an output path that cannot be written (a file where a folder goes, say)
        if exc.filename is None:
            raise
        return _usage_error(f"{exc.filename}: {exc.strerror}")
    except KeyboardInterrupt:
        print("qsdc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
