"""The parser of the ``qsdc`` command line: the top level, and each command group's parsers from its module."""

from __future__ import annotations

import argparse
import functools

from .. import __version__
from .arguments import Parser
from .bench import add_bench_parser
from .nodes import add_node_parsers
from .plans import add_plan_parsers
from .recordings import add_recording_parsers
from .runs import add_demo_parser, add_scenario_parsers
from .security import add_security_parsers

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


@functools.lru_cache(maxsize=1)
def build_parser() -> argparse.ArgumentParser:
    """The parser of the ``qsdc`` command line (built once per process: it takes ~30 ms, and parsing leaves it
    unchanged). Each command's ``func`` default is the function that runs it."""
    parser = Parser(
        prog="qsdc",
        description="Quantum-secure distributed control (QSDC) of microgrids: run the paper's scenarios in "
                    "process or as a multi-process ROS 2 network, record what an eavesdropper sees, replay and "
                    "attack the recordings, compare controllers, benchmark.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"qsdc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    add_scenario_parsers(sub)
    add_demo_parser(sub)
    add_plan_parsers(sub)
    add_node_parsers(sub)
    add_recording_parsers(sub)
    add_security_parsers(sub)
    add_bench_parser(sub)
    return parser
