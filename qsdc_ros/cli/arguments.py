"""What the commands' parsers share: the parser class, number types with bounds (one number, or a comma list),
controller choices, and the scenario a command line names."""

from __future__ import annotations

import argparse

from ..control.registry import names, quantum_names
from ..scenario import load_scenario
from ..scenario.loader import parse_assignments, settings_help
from ..schema.quantities import parse_number, parse_quantity
from ..schema.settings import RunSettings
from .errors import UsageError


class Parser(argparse.ArgumentParser):
    """argparse, but a bad command line is one line on stderr (the usage is in ``--help``), not a usage block."""

    def error(self, message: str):
        raise UsageError(f"{message} (see {self.prog} --help)", self.prog)


def _argument_type(parse):
    """``parse`` as an argparse ``type``: its ValueError, which says what was expected, is the usage error."""
    def argument(text: str):
        try:
            return parse(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    return argument


def whole(low: int | None, high: int | None = None):
    """An argparse ``type``: a whole number in [``low``, ``high``]; a usage error (status 2) saying so otherwise."""
    return _argument_type(lambda text: parse_number(text, whole=True, low=low, high=high))


def real(low: float | None = None, high: float | None = None, *, above: float | None = None,
         below: float | None = None):
    """An argparse ``type``: a finite number >= ``low``, <= ``high``, > ``above``, < ``below`` (those given)."""
    return _argument_type(lambda text: parse_number(text, low=low, high=high, above=above, below=below))


def numbers(**bounds):
    """An argparse ``type``: numbers separated by commas (``1,5,10``), each as :func:`parse_number` with
    ``bounds`` (``whole``, ``low``, ``high``, ``above``, ``below``) takes it; at least one."""
    def parse(text: str) -> list:
        items = [item.strip() for item in text.split(",") if item.strip()]
        if not items:
            raise ValueError(f"expected numbers separated by commas, got {text!r}")
        try:
            return [parse_number(item, **bounds) for item in items]
        except ValueError as exc:
            raise ValueError(str(exc) + (f" in {text!r}" if len(items) > 1 else "")) from None
    return _argument_type(parse)


def _time(text: str) -> float:
    value = parse_quantity(text, "time", bare_ok=True)  # its QuantityError is a ValueError
    if value <= 0:
        raise ValueError(f"expected a time > 0 s, got {text!r}")
    return value


#: an argparse ``type``: a time > 0 s, a bare number in s or with a unit (``10 ms``)
duration = _argument_type(_time)


def add_settings(p, what: str = "override a setting; repeatable") -> None:
    """``--seed N`` and ``--set KEY=VALUE`` (repeatable): the scenario's settings, read by :func:`settings_of`."""
    p.add_argument("--seed", type=whole(*RunSettings.setting("seed").whole_bounds), help="seed (same as --set seed=N)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help=what)


class _AsWritten(argparse.HelpFormatter):
    """argparse's help formatter, but a text of several lines (the settings list) is printed as written."""

    def _fill_text(self, text, width, indent):
        if "\n" not in text:
            return super()._fill_text(text, width, indent)
        return "".join(indent + line for line in text.splitlines(keepends=True))


def add_settings_help(p) -> None:
    """The settings ``--set`` takes, with their units and defaults (:func:`~qsdc_ros.scenario.loader.settings_help`),
    as the epilog of ``p``'s help."""
    p.epilog, p.formatter_class = settings_help(), _AsWritten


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
