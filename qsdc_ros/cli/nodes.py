"""``qsdc process`` and ``qsdc der|plant|eavesdropper|recorder|forger``: the processes of a ROS run, as the
launcher starts them or by hand. Their options are the node modules' own (:mod:`qsdc_ros.ros.nodes.command`);
anything after ``--ros-args`` goes to ROS."""

from __future__ import annotations

from ..ros.nodes.command import ABOUT, add_arguments, description, resolve_or_say
from .errors import EXIT_USAGE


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


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {name: _arguments(name) for name in ABOUT}
