"""The parser of the ``qsdc`` command line: the top level lists :data:`~qsdc_ros.cli.commands.COMMANDS`; each
command's module gives its own parser its arguments."""

from __future__ import annotations

import argparse
import functools
import importlib

from .. import __version__
from .arguments import Parser
from .commands import COMMANDS

EXAMPLES = """Examples:
  qsdc scenarios
  qsdc run three-node
  qsdc run two-node-mixed --controller qdc
  qsdc run three-node --set t_end=20 --set dt='5 ms'
  qsdc compare ac-step-load --controllers qsdc,dapi,none
  qsdc run ac-step-load --engine ros --out runs/ac
  qsdc attack runs/ac/eve
  qsdc plot runs/ac/run
  qsdc bench quantum --json bench.json
  qsdc intercept ac-step-load --controller qsdc-keyed --links 1>2 --set check_fraction=0.1
  qsdc keys ac-step-load --intercept-resend 1>2 --out runs/keys
  qsdc detect"""


@functools.cache
def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of the ``qsdc`` command line (built once per process, and parsing leaves it unchanged).

    Parameters
    ----------
    command : str, optional
        Only this command's arguments (the others, or all for a name that is none of them, are listed without
        theirs): what :func:`~qsdc_ros.cli.main.main` needs, and it imports only that command's module. Default:
        every command's.
    """
    parser = Parser(
        prog="qsdc",
        description="Quantum-secure distributed control (QSDC) of microgrids: run the paper's scenarios in "
                    "process or as a multi-process ROS 2 network, record what an eavesdropper sees, replay and "
                    "attack the recordings, compare controllers, benchmark.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"qsdc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module, summary) in COMMANDS.items():
        p = sub.add_parser(name, help=summary)
        if command is None or name == command:
            importlib.import_module(f"{__package__}.{module}").ARGUMENTS[name](p)
    return parser


def command_of(argv: list[str]) -> str | None:
    """The command ``argv`` names (its first word that is not an option; the top level has no option that takes
    a value), None for none."""
    return next((word for word in argv if not word.startswith("-")), None)
