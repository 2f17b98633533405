"""The ``qsdc`` command line: small front-end modules that parse the arguments, call the library and print.

- :mod:`.main`: :func:`main`, from arguments to exit status; :mod:`.errors`: how a command fails;
- :mod:`.commands`: every command, the module that holds it and its one-line help; :mod:`.parser`:
  :func:`build_parser`, the top level and each command's arguments from its module, imported when needed;
- the command groups, each with its commands' arguments and functions: :mod:`.runs` (scenarios, run, compare,
  sweep, demo), :mod:`.plans` (plan, ROS runs, host, collect), :mod:`.nodes` (process and the nodes),
  :mod:`.recordings` (plot, replay, health, layout), :mod:`.security` (attack, intercept, keys, detect,
  keystore), :mod:`.bench` (bench);
- what they share: :mod:`.arguments` (types, choices, the scenario named) and :mod:`.output` (the default
  output folder, progress, the printed results).
"""

from .errors import EXIT_USAGE, UsageError
from .main import main
from .parser import build_parser

__all__ = ["EXIT_USAGE", "UsageError", "build_parser", "main"]
