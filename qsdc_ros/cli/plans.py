"""``qsdc plan``, ROS runs (``qsdc run --engine ros``, ``qsdc run --plan``), ``qsdc host`` and ``qsdc collect``.

The options that shape a plan are the fields of :class:`~qsdc_ros.plan.options.PlanOptions`; their defaults
here are its defaults. The launcher is imported by the commands that start a run: it brings rclpy.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..kme.config import KmeFile
from ..plan import PlanOptions, build_plan, check_plan, load_plan
from ..plan.options import DEFAULTS
from ..ros.launch.launcher import LaunchError, run_ros
from ..ros.live.live_view import check_address
from ..ros.tools.collect import collect
from .arguments import add_quiet, add_settings, add_settings_help, controller_choices, real, settings_of, whole
from .errors import RunFailed, UsageError
from .output import Progress, output_dir, print_alarms, print_attempts, print_metrics, print_refusals, print_security

#: the options of ``qsdc run`` (besides those of :class:`PlanOptions`) that a plan file fixes
PLAN_FIXES = ("controller", "seed", "set")
#: the flag of each :class:`PlanOptions` field whose flag is not ``--field-name``
FLAGS = {"eavesdropper": "--no-eavesdropper", "recorder": "--no-recorder", "hosts": "--host",
         "lifecycle": "--no-lifecycle"}


def add_plan_options(p) -> None:
    """The options that shape a ROS run plan (``qsdc plan`` and ``qsdc run --engine ros``)."""
    d = DEFAULTS
    p.add_argument("--ders-per-process", type=whole(1), default=d.ders_per_process, metavar="N",
                   help=f"ros: DER nodes composed into one process (default {d.ders_per_process}: a process per DER; "
                        f"15: one for all)")
    p.add_argument("--compose", action="append", metavar="NAME=NODES",
                   help="ros: one process NAME for NODES, e.g. lockstep=plant,der1-15 (repeatable); the rest as "
                        "--ders-per-process says")
    p.add_argument("--executor", choices=["events", "single"], default=d.executor,
                   help=f"ros: rclpy executor of every process (default {d.executor})")
    p.add_argument("--no-lifecycle", action="store_true",
                   help="ros: no lifecycle_msgs services on the nodes (and no unplugging a DER by deactivating it): "
                        "fewer endpoints for DDS to discover in large runs")
    p.add_argument("--no-eavesdropper", action="store_true", help="ros: do not tap the links")
    p.add_argument("--no-recorder", action="store_true", help="ros: no run recorder (the bag DIR/run)")
    p.add_argument("--links", help="ros: links the eavesdropper taps, e.g. 1-2,3>4 (default all)")
    p.add_argument("--realtime", action="store_true", help="ros: pace the steps to the wall clock")
    p.add_argument("--timeout", type=real(above=0), default=d.timeout,
                   help=f"ros: s a DER may take to answer a step before it counts as disconnected "
                        f"(default {d.timeout:g})")
    p.add_argument("--startup-timeout", type=real(above=0), default=d.startup_timeout, metavar="S",
                   help=f"ros: s the plant waits for every node to be ready before it gives up "
                        f"(default {d.startup_timeout:g})")
    p.add_argument("--keystore", help="ros: authenticate channel packets with this keystore (qsdc keystore)")
    p.add_argument("--attack", help="ros: false data injection, forge:I>J[:PHASE] or replay:I>J[:LAG]")
    p.add_argument("--intercept-resend", action="store_true",
                   help="ros: the eavesdropper forwards every packet, measured and resent on the attacked links "
                        "(with --set link_keys=bb84 also their BB84 qubits, each measured in a random basis)")
    p.add_argument("--attacker", choices=["measure", "estimate"], default=d.attacker,
                   help=f"ros, --intercept-resend: one measurement per twin, or the optimal two-copy estimate "
                        f"resent as identical twins (default {d.attacker})")
    p.add_argument("--intercept-links", metavar="LINKS", help="ros, --intercept-resend: the attacked links "
                                                              "(default all)")
    p.add_argument("--fraction", type=real(above=0, high=1), default=d.fraction, metavar="Q",
                   help=f"ros, --intercept-resend: share of those links' packets she takes (default {d.fraction:g})")
    p.add_argument("--foxglove", nargs="?", const="8765", metavar="[HOST:]PORT",
                   help="ros: serve the run live to Foxglove over WebSocket (default port 8765 on 127.0.0.1; "
                        "0.0.0.0:PORT for other machines): what the recorder records, as it records it")


def plan_options(args) -> PlanOptions:
    """The :class:`PlanOptions` of a command line (``qsdc plan``'s host options where it has them)."""
    return PlanOptions(
        ders_per_process=args.ders_per_process, compose=args.compose, executor=args.executor,
        lifecycle=not args.no_lifecycle, eavesdropper=not args.no_eavesdropper, recorder=not args.no_recorder,
        links=args.links,
        realtime=args.realtime, timeout=args.timeout, startup_timeout=args.startup_timeout, keystore=args.keystore,
        attack=args.attack, intercept_resend=args.intercept_resend, attacker=args.attacker,
        intercept_links=args.intercept_links, fraction=args.fraction, foxglove=args.foxglove,
        hosts=getattr(args, "host", None), discovery=getattr(args, "discovery", None),
        domain_id=getattr(args, "domain_id", None), output=getattr(args, "output", None))


def plan_from_args(args):
    """The run plan the ``qsdc plan`` / ``qsdc run --engine ros`` options describe (PlanError if they do not fit)."""
    return build_plan(args.scenario, args.controller, settings_of(args), plan_options(args))


def refuse_reshaping(args) -> None:
    """With ``qsdc run --plan``: a usage error naming the options given that would change the plan."""
    given = [f"--{k}" for k in PLAN_FIXES if getattr(args, k) is not None]
    given += [FLAGS.get(k, f"--{k.replace('_', '-')}") for k in plan_options(args).changed()]
    if given:
        raise UsageError(f"{', '.join(given)} would change the plan; edit {args.plan} or write a new one with "
                         f"qsdc plan")


def checked_plan(path):
    """The plan file ``path``, checked in itself and against its scenario before any process starts (PlanError)."""
    plan = load_plan(path)
    check_plan(plan)
    return plan


def ros_output_dir(out: str | None, plan) -> Path:
    """Where a ROS run of ``plan`` writes: ``--out``, else the plan's output, else ``runs/SCENARIO-CONTROLLER-ros``."""
    return output_dir(out or plan.output, Path(plan.scenario).stem, plan.controller, "ros")


def check_kme_certificates(plan) -> None:
    """Before a run whose DERs take their keys from the KME a ``kme`` file names: one status call per DER with its
    certificate (to its first neighbour); UsageError, naming the first SAE the KME refuses, before anything
    starts."""
    scenario = plan.load_scenario()
    s = scenario.run_settings
    if s.key_source != "etsi014" or not s.kme:
        return
    from ..kme.client import check_certificate

    kme = KmeFile.load(s.kme)
    peers = {i: j for a, b in scenario.communication_edges for i, j in ((a, b), (b, a))}
    for i in scenario.der_ids:
        if i not in peers:
            continue
        sae = f"der{i}"
        reason = check_certificate(kme.url_of(sae), kme.ca_cert, *kme.cert_of(sae), f"der{peers[i]}")
        if reason is not None:
            raise UsageError(reason)


def run_plan(args, plan) -> int:
    """Run ``plan`` on this host (``qsdc run --plan`` / ``--engine ros``) and print where its results are."""
    check_kme_certificates(plan)
    outdir = ros_output_dir(args.out, plan)
    der_processes = sum(1 for p in plan.processes if all(n.startswith("der") for n in plan.process(p).nodes))
    shape = f"{len(plan.ders())} DERs in {der_processes} processes"
    progress = None if args.quiet else Progress(f"{Path(plan.scenario).stem} {plan.controller} (ros, {shape})")
    live = [n.foxglove for n in plan.by_role("recorder") if n.foxglove]
    if live:
        try:
            check_address(live[0])
        except ValueError as exc:
            raise UsageError(exc) from None
        print(f"live view: ws://{live[0]} (Foxglove: Open connection > Foxglove WebSocket; layout: "
              f"foxglove/qsdc-layout.json)", file=sys.stderr, flush=True)
    try:
        end = run_ros(plan, outdir, progress)
    except LaunchError as exc:
        raise RunFailed(exc) from None
    if end.lost:
        print(f"qsdc: warning: not answering at the end (left out by the plant): {', '.join(end.lost)}",
              file=sys.stderr)
    summary = json.loads((outdir / "summary.json").read_text())
    print(f"{summary['scenario']} ({plan.controller}, ros): results in {outdir}/")
    for name in ("plan.yaml", "summary.json", "trajectories.csv", "keys.json", "eve", "run"):
        if (outdir / name).exists():
            print(f"  {outdir / name}")
    print_refusals(summary["warnings"])
    print_attempts(summary)
    print_alarms(summary["alarms"])
    print_security(summary)
    print_metrics(summary["metrics"])
    return 0


def cmd_plan(args) -> int:
    """``qsdc plan``: write the plan (``--out``) or print it."""
    plan = plan_from_args(args)
    if args.out:
        plan.save(args.out)
        print(f"wrote {args.out}: {plan.scenario} with {plan.controller}, {len(plan.ders())} DER nodes in "
              f"{len(plan.processes)} processes, {len(plan.topics)} topics; run it with `qsdc run --plan {args.out}`")
    else:
        sys.stdout.write(plan.dumps())
    return 0


def cmd_host(args) -> int:
    """``qsdc host``: one host's share of a plan; 0 when the run completed with every node."""
    plan = checked_plan(args.plan)
    plan.host(args.name)
    me = f"qsdc host {args.name}"
    if plan.ros.domain_id is None:
        raise UsageError(f"{args.plan} has no ROS domain id; every host must use the same one "
                         f"(qsdc plan ... --domain-id N)", me)
    outdir = ros_output_dir(args.out, plan)
    processes = plan.processes_on(args.name)
    has_plant = plan.plant.process in {p.name for p in processes}
    progress = None if args.quiet or not has_plant else Progress(f"{me} ({len(processes)} processes)")
    if not args.quiet:
        print(f"{me}: starting {', '.join(p.name for p in processes)} in ROS domain {plan.ros.domain_id} "
              f"({plan.ros.discovery} discovery); outputs in {outdir}/", file=sys.stderr, flush=True)
    try:
        end = run_ros(plan, outdir, progress, host=args.name, control=args.control)
    except LaunchError as exc:
        raise RunFailed(exc, me) from None
    if end.lost:
        lost = {n: plan.host_of(n) for n in end.lost}
        raise RunFailed(f"the run {end.status}, but these nodes were lost: " + "; ".join(
            f"host {h}: {', '.join(n for n, hh in lost.items() if hh == h)}" for h in sorted(set(lost.values()))), me)
    print(f"{me}: run {end.status} ({end.detail}); stopped its processes")
    return 0 if end.status == "complete" else 130


def cmd_collect(args) -> int:
    """``qsdc collect``: the hosts' output folders into one."""
    try:
        files = collect([Path(d) for d in args.dirs], Path(args.out))
    except ValueError as exc:
        raise UsageError(exc) from None
    except OSError as exc:
        raise UsageError(f"{exc.filename}: cannot copy: {exc.strerror}") from None
    print(f"collected {len(files)} files into {args.out}/ (qsdc plot {args.out}/run, "
          f"qsdc attack {args.out}/eve)")
    return 0


def _plan_arguments(p) -> None:
    p.description = ("Write the run plan of SCENARIO as a ROS run: every node (DERs, plant, eavesdropper, "
                     "recorder, forger), the process and host it lives in, every topic with its writers, readers and "
                     "QoS, the ROS domain and discovery, the run id. Edit it (e.g. regroup the processes) and run it "
                     "with `qsdc run --plan FILE`.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--controller", choices=controller_choices(), help="default: the scenario's first")
    add_settings(p)
    p.add_argument("--out", metavar="FILE", help="plan file to write (default: print it)")
    add_plan_options(p)
    p.add_argument("--host", action="append", metavar="NAME[@ADDRESS]=NODES",
                   help="put NODES (e.g. plant,recorder or der1-8,eavesdropper) on host NAME; repeatable; nodes "
                        "not named go to the first host (default: one host, 'local')")
    p.add_argument("--discovery", metavar="MODE", help="localhost, subnet or peers:ADDR;ADDR (default: localhost "
                                                       "for one host, subnet for several)")
    p.add_argument("--domain-id", type=whole(0, 101), metavar="N",
                   help="ROS domain of the run (0-101; default: a free one at run time for one host, a random "
                        "one written into the plan for several)")
    p.add_argument("--output", metavar="DIR", help="the run's output folder every host writes to by default")
    add_settings_help(p)
    p.set_defaults(func=cmd_plan)


def _host_arguments(p) -> None:
    p.description = ("Start exactly the processes the plan puts on host NAME (composition as planned) in the "
                     "plan's ROS domain and discovery, and stop them in stages when the plant announces the end of "
                     "the run. Exit 0 when the run completed with every node; 1 when it failed, nodes never became "
                     "ready or were lost (one line says which nodes of which host), or the plant's host fell "
                     "silent.")
    p.add_argument("--plan", required=True, help="the run plan (qsdc plan ... --host ... writes one)")
    p.add_argument("--name", required=True, help="this host's name in the plan")
    p.add_argument("--out", metavar="DIR", help="output folder of this host (default: the plan's output)")
    p.add_argument("--control", metavar="FILE",
                   help="fault injection: carry out the lines appended to FILE during the run, 'kill PROCESS' "
                        "(SIGKILL; the run goes on without it) and 'restart PROCESS' (recorders add a file to "
                        "their bags); the plant is never killed")
    add_quiet(p)
    p.set_defaults(func=cmd_host)


def _collect_arguments(p) -> None:
    p.description = ("Copy the files of each host's output folder (summary, CSVs, plots, MCAPs, logs) into one "
                     "folder, after checking they belong to the same run.")
    p.add_argument("dirs", nargs="+", metavar="DIR")
    p.add_argument("--out", required=True, metavar="DIR")
    p.set_defaults(func=cmd_collect)


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {"plan": _plan_arguments, "host": _host_arguments, "collect": _collect_arguments}
