"""What the commands' parsers share: the parser class, number types with bounds, controller choices, and the
scenario a command line names."""

from __future__ import annotations

import argparse
import math

from ..control.registry import names, quantum_names
from ..scenario import load_scenario
from ..scenario.loader import parse_assignments
from .errors import UsageError


class Parser(argparse.ArgumentParser):
    """argparse, but a bad command line is one line on stderr (the usage is in ``--help``), not a usage block."""

    def error(self, message: str):
        raise UsageError(f"{message} (see {self.prog} --help)", self.prog)


def whole(low: int, high: int | None = None):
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


def real(low: float | None = None, high: float | None = None, *, above: float | None = None,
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


def add_settings(p, what: str = "override a setting; repeatable") -> None:
    """``--seed N`` and ``--set KEY=VALUE`` (repeatable): the scenario's settings, read by :func:`settings_of`."""
    p.add_argument("--seed", type=whole(0), help="seed (same as --set seed=N)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help=what)


def add_quiet(p) -> None:
    """``-q``/``--quiet``: no progress on stderr."""
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")


def controller_choices(quantum_only: bool = False) -> list[str]:
    """The registered controllers (``quantum_only``: those with quantum links), for ``--controller``."""
    return list(quantum_names() if quantum_only else names())


def settings_of(args) -> dict[str, str]:
    """The ``--set`` values of the command line, with ``--seed`` as the setting ``seed``."""
    values = parse_assignments(args.set)
    if args.seed is not None:
        values["seed"] = str(args.seed)
    return values


def scenario_of(args):
    """The scenario named on the command line, with ``--set`` and ``--seed`` applied."""
    return load_scenario(args.scenario, settings_of(args))


def has_links(scenario) -> bool:
    """True for a scenario of DERs on a communication graph (every model but eve-single-qubit's)."""
    return scenario.model in ("phase", "ac", "dc")
