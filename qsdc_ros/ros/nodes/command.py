"""The command lines of the node processes, read into plan nodes before rclpy starts. No rclpy at import.

``qsdc_process --plan P --name PROCESS`` (or ``qsdc process ...``) hosts every
node of a plan's process; ``qsdc_der``, ``qsdc_plant``, ``qsdc_eavesdropper``,
``qsdc_recorder`` and ``qsdc_forger`` (or ``qsdc der|plant|...``) host one node
each: ``--plan plan.yaml`` (``qsdc plan`` writes one; ``qsdc run`` writes the
one it runs into its output folder) with ``--node NODE``. Without a plan, a DER
or the plant can be started from a scenario (``--scenario S --der-id 3``), or
from ROS parameters (``--ros-args -p scenario:=S -p der_id:=3`` or ``--ros-args
--params-file f.yaml``, also ``-p plan:=plan.yaml -p node:=der3``); they then
use the scenario's minimal plan (no eavesdropper, no recorder, run id
``manual``), which every node started that way shares.

A command line that does not parse, or names no node, is one line on stderr and
exit status 2, found before rclpy is initialised (only reading ROS parameters
needs it).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from typing import Any

from ...control.registry import names as controller_names
from ...plan import PlanError, RunPlan, build_plan, load_plan
from ...scenario.loader import parse_assignments
from ...schema.errors import one_line

EXIT_USAGE = 2
#: the run id of plans built for nodes started by hand (they must agree without a plan file)
MANUAL_RUN_ID = "manual"
#: what each command hosts (its --help and the main command line's list of commands)
ABOUT = {
    "process": "one process of a run plan: its nodes on one executor",
    "der": "one DER node: its controller and quantum register",
    "plant": "the plant node: model, events, lockstep, /clock; writes the run's outputs",
    "eavesdropper": "taps the plan's channel links and records them to the bag DIR/eve",
    "recorder": "records measurements, commands, plant state, /clock, /diagnostics to DIR/run",
    "forger": "false data injection on the link the plan names: forged or replayed packets",
    "kme": "the run's own ETSI GS QKD 014 key manager (key_source=etsi014): its certificates and kme.yaml in DIR/kme",
}
#: the ROS parameters a DER started without --plan or --scenario reads (name -> default)
PARAMETERS: dict[str, Any] = {"plan": "", "node": "", "scenario": "", "der_id": 0, "controller": "", "settings": [""]}
ROS_ARGS = ("Anything after --ros-args goes to ROS, e.g. --ros-args -p plan:=plan.yaml -p node:=der3, "
            "-p scenario:=three-node -p der_id:=3, or --ros-args --params-file f.yaml.")


@dataclass(frozen=True)
class NodeCommand:
    """What a node process is asked to host.

    Attributes
    ----------
    plan : RunPlan
        The plan the nodes belong to.
    names : tuple of str
        The plan nodes to host (one executor for all of them).
    out : str or None
        The run's output folder: the plant's summary, CSVs and plots, the recorders' bags.
    ros_args : list of str
        ``--ros-args ...`` for rclpy (empty without).
    resume : bool
        The process is restarted in its run: its recorders add a file to their bags instead of replacing them.
    """

    plan: RunPlan
    names: tuple[str, ...]
    out: str | None = None
    ros_args: tuple[str, ...] = ()
    resume: bool = False


def description(command: str) -> str:
    """The ``--help`` description of ``qsdc COMMAND`` for a node command (``process``, ``der``, ...)."""
    if command == "process":
        return ("Host every node the plan puts in process NAME (several DERs, say) on one executor, until the run "
                "is done or SIGINT/SIGTERM. " + ROS_ARGS)
    about = ABOUT[command]
    return (f"{about[0].upper()}{about[1:]}. Without a plan, a DER or the plant uses the scenario's minimal plan (no "
            "eavesdropper, no recorder). " + ROS_ARGS)


def _der_id(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value


def add_arguments(parser: argparse.ArgumentParser, command: str) -> None:
    """The options of node command ``command`` (``process`` or a role) on ``parser``."""
    out_help = "the run's output folder (plant results, MCAP files)"
    if command == "process":
        parser.add_argument("--plan", required=True, help="the run plan (qsdc plan writes one)")
        parser.add_argument("--name", required=True, help="the process, as the plan names it (e.g. ders1-4, plant)")
        parser.add_argument("--out", metavar="DIR", help=out_help)
        parser.add_argument("--resume", action="store_true",
                            help="the process is restarted in its run: its recorders add the next file to their "
                                 "bags (DIR/run/run_1.mcap, ...) instead of replacing them")
        return
    parser.add_argument("--plan", help="the run plan this node belongs to (qsdc plan writes one)")
    parser.add_argument("--node", help="the node's name in the plan (default: the role, or der<ID>)")
    parser.add_argument("--scenario", help="without a plan: scenario name or .yaml path (der and plant only)")
    parser.add_argument("--controller", choices=list(controller_names()),
                        help="without a plan: the controller (default: the scenario's first)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="without a plan: as for qsdc run")
    parser.add_argument("--out", metavar="DIR", help=out_help)
    if command == "der":
        parser.add_argument("--der-id", type=_der_id, help="without a plan, or to pick der<ID> in it: the 1-based "
                                                           "DER id")


def split_ros_args(argv: list[str]) -> tuple[list[str], list[str]]:
    """(the command's own arguments, ``--ros-args`` and everything after it)."""
    if "--ros-args" in argv:
        cut = argv.index("--ros-args")
        return argv[:cut], argv[cut:]
    return argv, []


def _parameters(ros_args: list[str], names: dict[str, Any]) -> dict[str, Any]:
    """ROS parameters ``names`` (name -> default) as given by ``--ros-args`` (-p or --params-file)."""
    import rclpy
    from rclpy.exceptions import ParameterException

    from .runtime import init_context, shutdown

    ctx = init_context(ros_args)
    node = None
    try:
        node = rclpy.create_node("qsdc_der", context=ctx, start_parameter_services=False, enable_rosout=False)
        try:
            return {n: node.declare_parameter(n, default).value for n, default in names.items()}
        except ParameterException as exc:  # a parameter of the wrong type, say
            raise ValueError(f"--ros-args: {exc}") from None
    finally:
        shutdown(ctx, None, [node] if node else [])


def minimal_plan(scenario: str, controller: str | None, settings: list[str]) -> RunPlan:
    """The plan of a scenario's DERs and plant alone, as nodes started by hand share it."""
    return build_plan(scenario, controller or None, parse_assignments(settings), eavesdropper=False,
                      recorder=False, run_id=MANUAL_RUN_ID)


def resolve(command: str, args: argparse.Namespace, ros_args: list[str]) -> NodeCommand:
    """The plan and nodes that parsed arguments ``args`` of node command ``command`` name.

    Raises
    ------
    PlanError, ValueError
        One line: a plan that does not load, a process or node it lacks, a node of another role, a request
        that names no node.
    """
    given = tuple(ros_args)
    if command == "process":
        plan = load_plan(args.plan)
        return NodeCommand(plan, plan.process(args.name).nodes, args.out, given, args.resume)
    role = command
    if args.plan:
        plan = load_plan(args.plan)
        name = args.node or (f"der{args.der_id}" if role == "der" and getattr(args, "der_id", None) else role)
    elif args.scenario:
        if role not in ("der", "plant"):
            raise PlanError(f"qsdc {role}", "", "needs --plan (qsdc plan writes one)")
        if role == "der" and not args.der_id:
            raise PlanError("qsdc der", "--der-id", "which DER? (--der-id N)")
        plan = minimal_plan(args.scenario, args.controller, args.set)
        name = f"der{args.der_id}" if role == "der" else "plant"
    elif role == "der":
        p = _parameters(list(given), PARAMETERS) if given else PARAMETERS
        if p["plan"]:
            plan = load_plan(p["plan"])
            name = p["node"] or f"der{p['der_id']}"
        elif p["scenario"] and p["der_id"]:
            plan = minimal_plan(p["scenario"], p["controller"], [s for s in p["settings"] if s])
            name = f"der{p['der_id']}"
        else:
            raise PlanError("qsdc der", "", "give --plan P --node derN, --scenario S --der-id N, or ROS "
                                           "parameters (plan and node, or scenario and der_id)")
    else:
        raise PlanError(f"qsdc {role}", "", "give --plan P (or, for a DER or the plant, --scenario S)")
    if plan.node(name).role != role:
        raise PlanError(plan.source, "nodes", f"node {name} is a {plan.node(name).role}, not a {role}")
    return NodeCommand(plan, (name,), args.out, given)


def resolve_or_say(command: str, args: argparse.Namespace, ros_args: list[str], prog: str) -> NodeCommand | None:
    """:func:`resolve`, or None after saying on one line of stderr (``PROG: error: ...``) why not."""
    try:
        return resolve(command, args, ros_args)
    except (PlanError, ValueError) as exc:
        print(one_line(f"{prog}: error: {exc}"), file=sys.stderr, flush=True)
        return None


class _Parser(argparse.ArgumentParser):
    """argparse, but a bad command line is one line on stderr and exit status 2 (the usage is in ``--help``)."""

    def error(self, message: str):
        print(one_line(f"{self.prog}: error: {message} (see {self.prog} --help)"), file=sys.stderr, flush=True)
        raise SystemExit(EXIT_USAGE)


def parse(command: str, argv: list[str] | None = None, prog: str | None = None) -> NodeCommand:
    """The request of node command ``command``'s command line ``argv`` (default ``sys.argv[1:]``).

    Raises
    ------
    SystemExit
        Status 2 after one line on stderr when ``argv`` does not parse or names no node; status 0 after
        ``--help``.
    """
    prog = prog or f"qsdc_{command}"
    own, ros_args = split_ros_args(list(sys.argv[1:] if argv is None else argv))
    parser = _Parser(prog=prog, description=description(command))
    add_arguments(parser, command)
    request = resolve_or_say(command, parser.parse_args(own), ros_args, prog)
    if request is None:
        raise SystemExit(EXIT_USAGE)
    return request
