"""``qsdc process`` and ``qsdc der|plant|eavesdropper|recorder|forger``: the processes of a ROS run, as the
launcher starts them or by hand. Anything after ``--ros-args`` goes to ROS."""

from __future__ import annotations

from .arguments import controller_choices, whole
from .commands import COMMANDS


def cmd_node(args) -> int:
    """``qsdc process`` and the node commands: run them until the run ends (exit status 2 for a bad plan)."""
    from ..ros import entry  # rclpy

    if args.command == "process":
        return entry.process_main(args, args.ros_args)
    return entry.node_main(args, args.ros_args)


#: what every node command says about --ros-args
ROS_ARGS = ("Anything after --ros-args goes to ROS, e.g. --ros-args -p plan:=plan.yaml -p node:=der3, "
            "-p scenario:=three-node -p der_id:=3, or --ros-args --params-file f.yaml.")
#: the roles of the node commands
NODES = ("der", "plant", "eavesdropper", "recorder", "forger")


def _process_arguments(p) -> None:
    p.description = ("Host every node the plan puts in process NAME (several DERs, say) on one executor, until the "
                     "run is done or SIGINT/SIGTERM. " + ROS_ARGS)
    p.add_argument("--plan", required=True, help="the run plan (qsdc plan writes one)")
    p.add_argument("--name", required=True, help="the process, as the plan names it (e.g. ders1-4, plant)")
    p.add_argument("--out", metavar="DIR", help="the run's output folder (plant results, MCAP files)")
    p.set_defaults(func=cmd_node)


def _node_arguments(role: str):
    def add(p) -> None:
        what = COMMANDS[role].summary.removeprefix("(ROS) ")
        p.description = (f"{what[0].upper()}{what[1:]}. Without a plan, a DER or the plant uses the scenario's "
                         "minimal plan (no eavesdropper, no recorder). " + ROS_ARGS)
        p.add_argument("--plan", help="the run plan this node belongs to (qsdc plan writes one)")
        p.add_argument("--node", help="the node's name in the plan (default: the role, or der<ID>)")
        p.add_argument("--scenario", help="without a plan: scenario name or .yaml path (der and plant only)")
        p.add_argument("--controller", choices=controller_choices(),
                       help="without a plan: the controller (default: the scenario's first)")
        p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="without a plan: as for qsdc run")
        p.add_argument("--out", metavar="DIR", help="the run's output folder (plant results, MCAP files)")
        if role == "der":
            p.add_argument("--der-id", type=whole(1),
                           help="without a plan, or to pick der<ID> in it: the 1-based DER id")
        p.set_defaults(func=cmd_node)
    return add


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {"process": _process_arguments, **{role: _node_arguments(role) for role in NODES}}
