"""``qsdc process`` and ``qsdc der|plant|eavesdropper|recorder|forger``: the processes of a ROS run, as the
launcher starts them or by hand. Anything after ``--ros-args`` goes to ROS."""

from __future__ import annotations

import argparse

from .arguments import controller_choices, whole


def cmd_node(args) -> int:
    from ..ros import entry  # the ROS layer: rclpy

    if args.command == "process":
        return entry.process_main(args, args.ros_args)
    return entry.node_main(args, args.ros_args)


def add_node_parsers(sub) -> None:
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
    common.add_argument("--controller", choices=controller_choices(),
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
            p.add_argument("--der-id", type=whole(1),
                           help="without a plan, or to pick der<ID> in it: the 1-based DER id")
        p.set_defaults(func=cmd_node)
