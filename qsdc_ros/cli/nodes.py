"""``qsdc process`` and ``qsdc der|plant|eavesdropper|recorder|forger``: the processes of a ROS run, as the
launcher starts them or by hand. Their options are the node modules' own (:mod:`qsdc_ros.ros.nodes.command`);
anything after ``--ros-args`` goes to ROS. ``qsdc lifecycle``: a running node's lifecycle state, or a transition.
"""

from __future__ import annotations

import argparse

from ..plan import PlanError, load_plan
from ..ros.nodes.command import ABOUT, add_arguments, description, resolve_or_say
from .arguments import real
from .errors import EXIT_USAGE, UsageError


def cmd_node(args) -> int:
    """``qsdc process`` and the node commands: run them until the run ends (exit status 2 for a bad plan)."""
    command = resolve_or_say(args.command, args, args.ros_args, f"qsdc {args.command}")  # no rclpy before this
    if command is None:
        return EXIT_USAGE
    from ..ros.nodes.process import host_command  # rclpy

    return host_command(command)


def _arguments(name: str):
    def add(p) -> None:
        p.description = description(name)
        add_arguments(p, name)
        p.set_defaults(func=cmd_node)
    return add


ME = "qsdc lifecycle"


def cmd_lifecycle(args) -> int:
    """``qsdc lifecycle PLAN NODE [TRANSITION]``: print the node's state (after the transition, if one is given);
    1 when the node refused it or could not be reached."""
    from ..ros.tools.lifecycle_client import TRANSITIONS, LifecycleClient, LifecycleError  # rclpy

    if args.transition is not None and args.transition not in TRANSITIONS:
        raise UsageError(f"unknown transition {args.transition!r}; the transitions are {', '.join(TRANSITIONS)}", ME)
    try:
        plan = load_plan(args.plan)
    except (PlanError, OSError) as exc:
        raise UsageError(exc, ME) from None
    if plan.ros.domain_id is None:
        raise UsageError(f"{args.plan} names no ROS domain; give the plan.yaml the run wrote (RUN/plan.yaml)", ME)
    if args.node not in plan.nodes:
        raise UsageError(f"no node {args.node!r} in {args.plan}; nodes: {', '.join(list(plan.nodes)[:8])}"
                         + (" ..." if len(plan.nodes) > 8 else ""), ME)
    client = None
    try:
        client = LifecycleClient(plan, args.wait)
        state = client.change(args.node, args.transition) if args.transition else client.state(args.node)
    except LifecycleError as exc:
        print(f"qsdc lifecycle: {exc}")
        return 1
    finally:
        if client is not None:
            client.close()
    print(f"{args.node}: {state}")
    return 0


def _lifecycle_arguments(p) -> None:
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.description = ("The lifecycle state of a node of a running ROS run, or a transition of it, through the\n"
                     "lifecycle_msgs services every node offers (ros2 lifecycle get|set). Deactivating a DER of\n"
                     "an AC or DC run unplugs it from the grid at the plant's next step, as the plug-and-play\n"
                     "scenario's disconnect event does; activating it plugs it in again. Deactivating the plant\n"
                     "pauses the lockstep; a recorder refuses.")
    p.epilog = ("Examples (PLAN: the plan.yaml the run wrote, which holds its ROS domain):\n"
                "  qsdc lifecycle runs/ac/plan.yaml der3\n  qsdc lifecycle runs/ac/plan.yaml der3 deactivate\n"
                "  qsdc lifecycle runs/ac/plan.yaml der3 activate")
    p.add_argument("plan", metavar="PLAN", help="the run's plan.yaml (RUN/plan.yaml)")
    p.add_argument("node", metavar="NODE", help="a node of the plan: der3, plant, recorder, ...")
    p.add_argument("transition", nargs="?", metavar="TRANSITION", help="activate, deactivate or shutdown")
    p.add_argument("--wait", type=real(above=0), default=30.0, metavar="S",
                   help="s to wait for the node's services and its answer (default 30)")
    p.set_defaults(func=cmd_lifecycle)


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {**{name: _arguments(name) for name in ABOUT}, "lifecycle": _lifecycle_arguments}
